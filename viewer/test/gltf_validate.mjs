// The Khronos glTF validator (npm gltf-validator) on .glb files: no errors and no warnings.
// usage: node gltf_validate.mjs FILE.glb...
// Infos are allowed only where the validator says it cannot look: EXT_meshopt_compression is not
// one of its extensions, so it reports it as unsupported and the compressed buffer, which it
// cannot see being read, as unused. A control run first: the first uncompressed file with one
// index pointed outside its mesh must fail, so a validator that accepts anything is noticed.
import validator from 'gltf-validator';
import { readFileSync } from 'node:fs';

const glbJson = (bytes) => {
  const view = new DataView(bytes.buffer, bytes.byteOffset);
  const length = view.getUint32(12, true);
  return { json: JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + length))),
           bin: 20 + length + 8 };
};
const compressed = (json) => (json.extensionsUsed || []).includes('EXT_meshopt_compression');
const allowed = (m, json) => m.severity >= 2 && compressed(json) &&
  ((m.code === 'UNSUPPORTED_EXTENSION' && m.message.includes('EXT_meshopt_compression')) ||
   (m.code === 'UNUSED_OBJECT' && m.pointer === '/buffers/0'));

const files = process.argv.slice(2);
let failed = false;
for (const file of files) {
  const bytes = new Uint8Array(readFileSync(file));
  const { json } = glbJson(bytes);
  const report = await validator.validateBytes(bytes, { maxIssues: 100 });
  const { numErrors, numWarnings, messages } = report.issues;
  const unexpected = messages.filter((m) => !allowed(m, json));
  if (numErrors || numWarnings || unexpected.length) {
    failed = true;
    console.error(`FAIL: ${file}: ${numErrors} errors, ${numWarnings} warnings`);
    for (const m of unexpected.slice(0, 10)) console.error(`  ${m.code} at ${m.pointer}: ${m.message}`);
  } else {
    const info = report.info;
    console.log(`valid: ${file} (${bytes.length} bytes, ${info.drawCallCount} meshes, ` +
                `${info.totalVertexCount} vertices, ${info.animationCount} animation` +
                `${compressed(json) ? ', EXT_meshopt_compression' : ''})`);
  }
}

const control = files.find((f) => !compressed(glbJson(new Uint8Array(readFileSync(f))).json));
if (control) {
  const bytes = new Uint8Array(readFileSync(control));
  const { json, bin } = glbJson(bytes);
  const accessor = json.accessors[json.meshes[0].primitives[0].indices];
  const view = json.bufferViews[accessor.bufferView];
  new DataView(bytes.buffer).setUint32(bin + (view.byteOffset || 0), 0xfffffff0, true);
  const report = await validator.validateBytes(bytes, { maxIssues: 10 });
  if (!report.issues.messages.some((m) => m.code === 'ACCESSOR_INDEX_OOB' && m.severity === 0)) {
    failed = true;
    console.error('FAIL: the validator accepted an index outside its mesh');
  } else {
    console.log('control: an index outside its mesh is an error (ACCESSOR_INDEX_OOB)');
  }
}
process.exit(failed ? 1 : 0);
