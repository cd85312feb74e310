// libm.js against correctly rounded values (mpmath, 300 bits) at arguments where V8's Math.sin /
// acos / pow are an ulp off them (and off glibc's, which the C++ frames use): the player's rigid
// and normalized frames are bit-identical to the files' only with these. usage: node libm_test.mjs
import { sin, acos, pow } from '../src/libm.js';

const CASES = [  // [function, arguments..., correctly rounded value]
  ['pow', 7.798729832430433, 0.5833637540868722, 3.3141670622532193],
  ['pow', 0.07316718348309603, 0.5659444657232384, 0.22764919367955108],
  ['pow', 0.48586078835065233, 0.6357030552508618, 0.6319964307643621],
  ['pow', 4.157760936344062, 0.17777741896317012, 1.2883066460141166],
  ['pow', 115.47236835730618, 0.11543657388297801, 1.7301565550247735],
  ['pow', 0.11535387094202092, 0.1371290691133209, 0.7436650047059604],
  ['acos', 0.41407819415687996, 1.1438664622787094],
  ['acos', 0.6242599929112407, 0.8966124022787361],
  ['acos', 0.15006203235854954, 1.4201653114952595],
  ['acos', 0.8895493764772845, 0.4744385010537178],
  ['acos', 0.7543851796616466, 0.7160793213423101],
  ['acos', 0.925952266154386, 0.3872468573851175],
  ['sin', 0.20936266588275285, 0.20783652508096265],
  ['sin', 0.8510847522466343, 0.7519958811890665],
  ['sin', 1.2849725658818447, 0.9594297205602412],
  ['sin', 0.13139767684981604, 0.13101989865231367],
  ['sin', 1.000723592177816, 0.8418617230049096],
];
const ours = { sin, acos, pow };
let failures = 0, mathOff = 0;
for (const [name, ...rest] of CASES) {
  const want = rest.pop();
  const got = ours[name](...rest);
  if (got !== want) { console.error(`FAIL: ${name}(${rest.join(', ')}) = ${got}, correctly rounded ${want}`); ++failures; }
  if (Math[name](...rest) !== want) ++mathOff;
}
if (failures) process.exit(1);
console.log(`libm ok: ${CASES.length} correctly rounded (Math.* is off in ${mathOff} of them here)`);
