#include "frames/glb_meshopt.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/errors.h"

namespace metamorph {
namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr int kElementArrayBuffer = 34963;
const char* const kExtension = "EXT_meshopt_compression";

[[noreturn]] void unexpected(const std::string& what) {
  throw InternalError("compress_glb_with_meshopt: " + what);
}

std::uint32_t read_u32(std::string_view bytes, std::size_t at) {
  if (at + 4 > bytes.size()) unexpected("truncated file");
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);  // GLB is little-endian, as every target here
  return v;
}

void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<char*>(&v), 4); }

struct Glb {
  nlohmann::json json;
  std::string_view bin;
};

Glb split_glb(std::string_view glb) {
  if (read_u32(glb, 0) != kGlbMagic || read_u32(glb, 4) != 2) unexpected("not a glTF 2 binary");
  const std::uint32_t json_length = read_u32(glb, 12);
  if (read_u32(glb, 16) != kJsonChunk) unexpected("no JSON chunk");
  const std::size_t bin_at = 20 + std::size_t{json_length};
  if (bin_at + 8 > glb.size() || read_u32(glb, bin_at + 4) != kBinChunk) unexpected("no BIN chunk");
  const std::uint32_t bin_length = read_u32(glb, bin_at);
  if (bin_at + 8 + bin_length > glb.size()) unexpected("truncated BIN chunk");
  return {nlohmann::json::parse(glb.substr(20, json_length)), glb.substr(bin_at + 8, bin_length)};
}

std::string join_glb(const nlohmann::json& json, std::string_view bin) {
  std::string text = json.dump();
  text.append((4 - text.size() % 4) % 4, ' ');  // chunks are 4-byte aligned: JSON pads with spaces
  std::string chunk(bin);
  chunk.append((4 - chunk.size() % 4) % 4, '\0');
  std::string out;
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + chunk.size()));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kJsonChunk);
  out += text;
  put_u32(out, static_cast<std::uint32_t>(chunk.size()));
  put_u32(out, kBinChunk);
  out += chunk;
  return out;
}

int element_bytes(const nlohmann::json& accessor) {
  static const std::map<int, int> component = {{5120, 1}, {5121, 1}, {5122, 2},
                                               {5123, 2}, {5125, 4}, {5126, 4}};
  static const std::map<std::string, int> width = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
  return component.at(accessor.at("componentType").get<int>()) *
         width.at(accessor.at("type").get<std::string>());
}

/// The element size of every buffer view, from the accessors that read it.
std::vector<int> view_strides(const nlohmann::json& gltf) {
  std::vector<int> stride(gltf.at("bufferViews").size(), 0);
  for (const auto& accessor : gltf.at("accessors")) {
    const std::size_t view = accessor.at("bufferView").get<std::size_t>();
    const int bytes = element_bytes(accessor);
    if (accessor.value("byteOffset", 0) != 0 || (stride[view] != 0 && stride[view] != bytes))
      unexpected("a buffer view read with two layouts");
    stride[view] = bytes;
  }
  return stride;
}

/// Appends one view's encoded bytes to `out`; returns the extension object's mode.
std::string encode_view(std::string_view data, int stride, bool indices, std::string& out) {
  const std::size_t count = data.size() / stride;
  std::vector<unsigned char> encoded;
  std::size_t size = 0;
  if (indices) {
    if (stride != 4) unexpected("indices that are not uint32");
    std::vector<unsigned int> values(count);
    std::memcpy(values.data(), data.data(), data.size());
    unsigned int vertices = 0;
    for (unsigned int i : values) vertices = std::max(vertices, i + 1);
    encoded.resize(meshopt_encodeIndexSequenceBound(count, vertices));
    size = meshopt_encodeIndexSequence(encoded.data(), encoded.size(), values.data(), count);
  } else {
    if (stride % 4 != 0 || stride > 256) unexpected("an attribute stride meshopt cannot encode");
    encoded.resize(meshopt_encodeVertexBufferBound(count, stride));
    size = meshopt_encodeVertexBuffer(encoded.data(), encoded.size(), data.data(), count, stride);
  }
  if (size == 0) unexpected("meshopt encoding failed");
  out.append(reinterpret_cast<const char*>(encoded.data()), size);
  return indices ? "INDICES" : "ATTRIBUTES";
}

}  // namespace

std::string compress_glb_with_meshopt(std::string_view glb) {
  Glb file = split_glb(glb);
  nlohmann::json& gltf = file.json;
  if (gltf.at("buffers").size() != 1) unexpected("more than one buffer");
  // The formats the extension's specification defines (newer encoders can write others).
  meshopt_encodeVertexVersion(0);
  const std::vector<int> strides = view_strides(gltf);
  std::string bin;
  for (std::size_t i = 0; i < strides.size(); ++i) {
    nlohmann::json& view = gltf["bufferViews"][i];
    const std::size_t offset = view.value("byteOffset", std::size_t{0});
    const std::size_t length = view.at("byteLength").get<std::size_t>();
    if (strides[i] == 0 || length % strides[i] != 0 || offset + length > file.bin.size())
      unexpected("a buffer view without a whole number of elements");
    const std::size_t compressed_at = bin.size();
    const bool indices = view.value("target", 0) == kElementArrayBuffer;
    const std::string mode = encode_view(file.bin.substr(offset, length), strides[i], indices, bin);
    const std::size_t compressed_length = bin.size() - compressed_at;
    bin.append((4 - bin.size() % 4) % 4, '\0');  // the next view starts 4-byte aligned
    view["buffer"] = 1;  // the fallback: the uncompressed layout, without data
    view["extensions"][kExtension] = {{"buffer", 0},
                                      {"byteOffset", compressed_at},
                                      {"byteLength", compressed_length},
                                      {"byteStride", strides[i]},
                                      {"count", length / strides[i]},
                                      {"mode", mode}};
  }
  gltf["buffers"] = {
      {{"byteLength", bin.size()}},
      {{"byteLength", file.bin.size()}, {"extensions", {{kExtension, {{"fallback", true}}}}}}};
  for (const char* list : {"extensionsUsed", "extensionsRequired"})
    gltf[list].push_back(kExtension);
  return join_glb(gltf, bin);
}

}  // namespace metamorph
