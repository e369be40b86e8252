#include "engine/mesh/gltf_sizes.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/base64.h"
#include "engine/io/confined_path.h"
#include "engine/io/file_error.h"
#include "engine/io/json_text.h"
#include "engine/io/regular_file.h"
#include "engine/io/text_excerpt.h"
#include "engine/mesh/mesh_error.h"

namespace atlas {
namespace {

using Json = nlohmann::json;
using u128 = unsigned __int128;  // sums of declared sizes, which must not wrap

constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

/// The container of a glTF file: its JSON text and, for a GLB, its binary chunk.
struct Container {
  std::string_view json;
  std::optional<std::string_view> bin;
};

uint32_t le32(const std::string& b, size_t at) {
  return static_cast<uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}

/// The GLB header and chunks (version 2: a JSON chunk and an optional BIN chunk; version 1: JSON
/// content, then the body), each length checked against the bytes that follow it.
Container glb_container(const std::string& path, const std::string& b) {
  const auto fail = [&](const std::string& what) { throw MeshError(path, what); };
  if (b.size() < 12)
    fail("is too short for a GLB (its header alone is 12 bytes; the file has " + std::to_string(b.size()) + ")");
  if (b.compare(0, 4, "glTF") != 0) fail("is not a GLB: it does not start with the magic 'glTF'");
  const uint32_t version = le32(b, 4), length = le32(b, 8);
  if (length > b.size())
    fail("its GLB header declares " + std::to_string(length) + " bytes but the file has " + std::to_string(b.size()));
  if (version != 1 && version != 2) fail("GLB version " + std::to_string(version) + " is not 1 or 2");
  if (length < 20) fail("its GLB header declares " + std::to_string(length) + " bytes, too few for a chunk");
  const uint32_t first = le32(b, 12);
  if (first > length - 20)
    fail("its JSON chunk declares " + std::to_string(first) + " bytes but only " + std::to_string(length - 20) +
         " follow");
  Container c;
  c.json = std::string_view(b).substr(20, first);
  if (version == 1) {
    c.bin = std::string_view(b).substr(20 + first, length - 20 - first);
    return c;
  }
  if (le32(b, 16) != kJsonChunk) fail("its first chunk is not the JSON chunk a GLB must start with");
  const size_t at = 20 + size_t(first);
  if (at + 8 <= length && le32(b, at + 4) == kBinChunk) {
    const uint32_t bin = le32(b, at);
    if (bin > length - at - 8)
      fail("its BIN chunk declares " + std::to_string(bin) + " bytes but only " + std::to_string(length - at - 8) +
           " follow");
    c.bin = std::string_view(b).substr(at + 8, bin);
  }
  return c;
}

/// A URI's percent-escapes decoded (RFC 3986), as a file name.
std::string percent_decoded(std::string_view uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    const auto hex = [](char c) {
      return c >= '0' && c <= '9'   ? c - '0'
             : c >= 'a' && c <= 'f' ? c - 'a' + 10
             : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                    : -1;
    };
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

/// The checks of one parsed glTF document against the bytes behind it.
class GltfCheck {
 public:
  /// `file_bytes`: the size of the glTF file itself, part of what bounds a zero-filled accessor.
  GltfCheck(const std::string& path, const Json& doc, std::optional<std::string_view> bin, uint64_t file_bytes)
      : path_(path), doc_(doc), bin_(bin), file_bytes_(file_bytes) {}

  void run() {
    if (!doc_.is_object()) fail("its JSON is not an object, so it is not a glTF");
    const bool version1 = doc_.contains("buffers") && doc_["buffers"].is_object();
    if (version1) return check_version1_buffers();
    check_buffers();
    check_buffer_views();
    check_accessors();
    check_meshes();
    check_images();
    check_skins();
  }

 private:
  struct Buffer {
    uint64_t length = 0;
    std::string owned;       // a data URI's or a file's bytes
    std::string_view bytes;  // what the buffer's bytes are (owned, or the GLB's BIN chunk)
  };
  struct View {
    uint64_t buffer = 0, offset = 0, length = 0, stride = 0;
  };
  struct Accessor {
    uint64_t count = 0, offset = 0, component = 0, components = 0;
    std::optional<uint64_t> view;
    int component_type = 0;
    std::string type;
  };

  [[noreturn]] void fail(const std::string& what) const { throw MeshError(path_, what); }

  /// The array `key` of the document (empty when absent); anything else is refused.
  const Json& array(const char* key) const {
    static const Json empty = Json::array();
    if (!doc_.contains(key)) return empty;
    if (!doc_[key].is_array()) fail(std::string("\"") + key + "\" must be an array");
    return doc_[key];
  }

  /// A whole number >= 0 at `key` of `j`, or `fallback` when absent (nothing: required).
  uint64_t whole(const Json& j, const char* key, const std::string& where, std::optional<uint64_t> fallback) const {
    if (!j.contains(key)) {
      if (fallback) return *fallback;
      fail(where + " has no \"" + key + "\"");
    }
    const Json& v = j[key];
    if (!v.is_number_unsigned())
      fail(where + ": \"" + key + "\" must be a whole number >= 0, got " + quoted_excerpt(json_text(v, -1), 24));
    return v.get<uint64_t>();
  }

  /// An index into an earlier-checked list of `n` elements of kind `what`.
  uint64_t index(const Json& j, const char* key, const std::string& where, size_t n, const char* what) const {
    const uint64_t i = whole(j, key, where, std::nullopt);
    if (i >= n) fail(where + " names " + what + " " + std::to_string(i) + ", but there are " + std::to_string(n));
    return i;
  }

  /// The bytes behind buffer `i` with uri `uri` (absent: the GLB's BIN chunk), at most `length` read.
  Buffer buffer_bytes(const std::string& where, const Json& b, uint64_t length, bool may_be_bin) {
    Buffer out;
    out.length = length;
    if (!b.contains("uri")) {
      if (!may_be_bin || !bin_) fail(where + " has no uri and is not the GLB's BIN chunk");
      if (length > bin_->size())
        fail(where + " declares " + std::to_string(length) + " bytes but the BIN chunk holds " +
             std::to_string(bin_->size()));
      out.bytes = *bin_;
      return out;
    }
    if (!b["uri"].is_string()) fail(where + ": \"uri\" must be a string");
    const std::string uri = b["uri"];
    if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      if (comma == std::string::npos) fail(where + "'s data URI has no ',' before its data");
      const std::string_view header = std::string_view(uri).substr(5, comma - 5);
      const std::string_view payload = std::string_view(uri).substr(comma + 1);
      if (header.size() >= 7 && header.substr(header.size() - 7) == ";base64") {
        const std::optional<std::string> decoded = base64_decode(payload);
        if (!decoded) fail(where + "'s data URI is not valid base64");
        out.owned = *decoded;
      } else {
        out.owned = percent_decoded(payload);
      }
      if (length > out.owned.size())
        fail(where + " declares " + std::to_string(length) + " bytes but its data URI holds " +
             std::to_string(out.owned.size()));
    } else {
      const std::string file = resolve_reference(path_, percent_decoded(uri), where + "'s uri");
      const RegularFile opened = open_regular_file(file);
      if (length > opened.size())
        fail(where + " declares " + std::to_string(length) + " bytes but " + quoted_excerpt(uri, 80) + " holds " +
             std::to_string(opened.size()));
      out.owned = opened.read_prefix(length);
    }
    out.bytes = out.owned;
    return out;
  }

  void check_buffers() {
    const Json& list = array("buffers");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "buffer " + std::to_string(i);
      if (!list[i].is_object()) fail(where + " is not an object");
      const uint64_t length = whole(list[i], "byteLength", where, std::nullopt);
      buffers_.push_back(buffer_bytes(where, list[i], length, i == 0));
    }
  }

  // glTF 1.0 keys its buffers by name; only their sizes and files are checked.
  void check_version1_buffers() {
    for (const auto& [name, b] : doc_["buffers"].items()) {
      const std::string where = "buffer " + quoted_excerpt(name, 40);
      if (!b.is_object()) fail(where + " is not an object");
      const uint64_t length = whole(b, "byteLength", where, uint64_t{0});
      buffer_bytes(where, b, length, name == "binary_glTF");
    }
  }

  void check_buffer_views() {
    const Json& list = array("bufferViews");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "bufferView " + std::to_string(i);
      if (!list[i].is_object()) fail(where + " is not an object");
      View v;
      v.buffer = index(list[i], "buffer", where, buffers_.size(), "buffer");
      v.offset = whole(list[i], "byteOffset", where, uint64_t{0});
      v.length = whole(list[i], "byteLength", where, std::nullopt);
      v.stride = whole(list[i], "byteStride", where, uint64_t{0});
      if (v.stride != 0 && (v.stride < 4 || v.stride > 252))
        fail(where + ": byteStride " + std::to_string(v.stride) + " is outside glTF's 4 to 252");
      const uint64_t size = buffers_[v.buffer].length;
      if (u128(v.offset) + v.length > size)
        fail(where + " (offset " + std::to_string(v.offset) + ", length " + std::to_string(v.length) +
             ") runs past the end of buffer " + std::to_string(v.buffer) + " (" + std::to_string(size) + " bytes)");
      views_.push_back(v);
    }
  }

  /// The bytes `count` elements of `element` bytes need from `offset` with `stride`, against view `v`.
  void check_span(const std::string& where, uint64_t v, uint64_t offset, uint64_t count, uint64_t element,
                  uint64_t stride) const {
    if (count == 0) return;
    const u128 need = u128(offset) + u128(stride) * (count - 1) + element;
    if (need > views_[v].length)
      fail(where + " declares " + std::to_string(count) + " elements of " + std::to_string(element) +
           " bytes, which need " +
           (need > UINT64_MAX ? std::string("more than 2^64") : std::to_string(uint64_t(need))) +
           " bytes of bufferView " + std::to_string(v) + ", but it holds " + std::to_string(views_[v].length));
  }

  void check_accessors() {
    const Json& list = array("accessors");
    u128 all_bytes = 0;
    for (const Buffer& b : buffers_) all_bytes += b.length;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "accessor " + std::to_string(i);
      const Json& a = list[i];
      if (!a.is_object()) fail(where + " is not an object");
      Accessor acc;
      acc.component_type = static_cast<int>(whole(a, "componentType", where, std::nullopt));
      switch (acc.component_type) {
        case 5120:
        case 5121:
          acc.component = 1;
          break;
        case 5122:
        case 5123:
          acc.component = 2;
          break;
        case 5125:
        case 5126:
          acc.component = 4;
          break;
        default:
          fail(where + ": componentType " + std::to_string(acc.component_type) + " is not one glTF defines");
      }
      if (!a.contains("type") || !a["type"].is_string()) fail(where + " has no string \"type\"");
      acc.type = a["type"];
      static const std::pair<const char*, uint64_t> kTypes[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                                {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
      for (const auto& [name, n] : kTypes)
        if (acc.type == name) acc.components = n;
      if (acc.components == 0) fail(where + ": type " + quoted_excerpt(acc.type) + " is not one glTF defines");
      acc.count = whole(a, "count", where, std::nullopt);
      acc.offset = whole(a, "byteOffset", where, uint64_t{0});
      const uint64_t element = acc.component * acc.components;
      if (a.contains("bufferView")) {
        acc.view = index(a, "bufferView", where, views_.size(), "bufferView");
        const uint64_t stride = views_[*acc.view].stride != 0 ? views_[*acc.view].stride : element;
        check_span(where, *acc.view, acc.offset, acc.count, element, stride);
      } else if (u128(acc.count) * element > all_bytes + file_bytes_) {
        // Zero-filled by the reader: as many bytes as it declares, from nothing.
        fail(where + " has no bufferView and declares " + std::to_string(acc.count) + " zero-filled elements of " +
             std::to_string(element) + " bytes, more than the file and its buffers hold");
      }
      if (a.contains("sparse")) check_sparse(where, a["sparse"], acc.count, element);
      accessors_.push_back(acc);
    }
  }

  void check_sparse(const std::string& where, const Json& s, uint64_t count, uint64_t element) const {
    const std::string at = where + "'s sparse part";
    if (!s.is_object() || !s.contains("indices") || !s.contains("values") || !s["indices"].is_object() ||
        !s["values"].is_object())
      fail(at + " needs \"count\", \"indices\" and \"values\"");
    const uint64_t n = whole(s, "count", at, std::nullopt);
    if (n > count) fail(at + " replaces " + std::to_string(n) + " elements of " + std::to_string(count));
    const Json& ix = s["indices"];
    const uint64_t type = whole(ix, "componentType", at + "'s indices", std::nullopt);
    const uint64_t size = type == 5121 ? 1 : type == 5123 ? 2 : type == 5125 ? 4 : 0;
    if (size == 0) fail(at + "'s indices: componentType " + std::to_string(type) + " is not an unsigned integer type");
    const uint64_t iv = index(ix, "bufferView", at + "'s indices", views_.size(), "bufferView");
    check_span(at + "'s indices", iv, whole(ix, "byteOffset", at, uint64_t{0}), n, size, size);
    const Json& vals = s["values"];
    const uint64_t vv = index(vals, "bufferView", at + "'s values", views_.size(), "bufferView");
    check_span(at + "'s values", vv, whole(vals, "byteOffset", at, uint64_t{0}), n, element, element);
  }

  /// The unsigned integer at element `k` of index accessor `acc`.
  uint64_t index_value(const Accessor& acc, uint64_t k) const {
    const View& v = views_[*acc.view];
    const uint64_t stride = v.stride != 0 ? v.stride : acc.component;
    const std::string_view bytes = buffers_[v.buffer].bytes;
    const size_t at = static_cast<size_t>(v.offset + acc.offset + stride * k);
    uint64_t value = 0;
    for (uint64_t b = 0; b < acc.component; ++b)
      value |= uint64_t(static_cast<unsigned char>(bytes[at + b])) << (8 * b);
    return value;
  }

  void check_meshes() {
    const Json& list = array("meshes");
    for (size_t m = 0; m < list.size(); ++m) {
      const std::string mesh = "mesh " + std::to_string(m);
      if (!list[m].is_object() || !list[m].contains("primitives") || !list[m]["primitives"].is_array())
        fail(mesh + " has no \"primitives\" array");
      const Json& prims = list[m]["primitives"];
      for (size_t p = 0; p < prims.size(); ++p) {
        const std::string where = mesh + " primitive " + std::to_string(p);
        const Json& prim = prims[p];
        if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object())
          fail(where + " has no \"attributes\" object");
        for (const auto& [name, a] : prim["attributes"].items()) {
          (void)a;
          index(prim["attributes"], name.c_str(), where + "'s attribute " + quoted_excerpt(name), accessors_.size(),
                "accessor");
        }
        if (!prim.contains("indices")) continue;
        const Accessor& idx = accessors_[index(prim, "indices", where, accessors_.size(), "accessor")];
        if (idx.type != "SCALAR" ||
            (idx.component_type != 5121 && idx.component_type != 5123 && idx.component_type != 5125))
          fail(where + ": its indices must be unsigned integer scalars");
        if (!prim["attributes"].contains("POSITION") || !idx.view) continue;
        const uint64_t vertices = accessors_[prim["attributes"]["POSITION"].get<uint64_t>()].count;
        const bool triangles = whole(prim, "mode", where, uint64_t{4}) == 4;
        for (uint64_t k = 0; k < idx.count; ++k) {
          const uint64_t v = index_value(idx, k);
          if (v < vertices) continue;
          fail(where + ": " +
               (triangles ? "face " + std::to_string(k / 3 + 1) + " (index " + std::to_string(k) + ")"
                          : "index " + std::to_string(k)) +
               " refers to vertex " + std::to_string(v) + " but " + std::to_string(vertices) + " are defined");
        }
      }
    }
  }

  // Images are not read for geometry, but a uri that leaves the folder or names a FIFO is refused
  // all the same; a missing texture only renders grey.
  /// Skins: glTF lets a skin leave out inverseBindMatrices (identity then), but Assimp 5.2's reader
  /// dereferences the missing accessor and crashes (a fuzz finding, tests/fuzz/findings); such a
  /// skin is refused, as is one whose matrices are not an accessor.
  void check_skins() const {
    const Json& skins = array("skins");
    for (size_t k = 0; k < skins.size(); ++k) {
      const std::string what = "skin " + std::to_string(k);
      if (!skins[k].is_object()) fail(what + " is not an object");
      const auto it = skins[k].find("inverseBindMatrices");
      if (it == skins[k].end())
        fail(what + " has no inverseBindMatrices: valid glTF (identity matrices), but the mesh reader (Assimp 5.2) "
                    "crashes on it; remove the skin or give its matrices");
      if (!it->is_number_unsigned() || it->get<uint64_t>() >= accessors_.size())
        fail(what + ": inverseBindMatrices is not one of the " + std::to_string(accessors_.size()) + " accessors");
    }
  }

  void check_images() {
    const Json& list = array("images");
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_object() || !list[i].contains("uri")) continue;
      if (!list[i]["uri"].is_string()) fail("image " + std::to_string(i) + ": \"uri\" must be a string");
      const std::string uri = list[i]["uri"];
      if (uri.rfind("data:", 0) == 0) continue;
      resolve_reference(path_, percent_decoded(uri), "image " + std::to_string(i) + "'s uri", IfMissing::kAllow);
    }
  }

  const std::string& path_;
  const Json& doc_;
  std::optional<std::string_view> bin_;
  uint64_t file_bytes_;
  std::vector<Buffer> buffers_;
  std::vector<View> views_;
  std::vector<Accessor> accessors_;
};

}  // namespace

void check_gltf_sizes(const std::string& path, const std::string& bytes, bool glb) {
  Container c;
  if (glb) {
    c = glb_container(path, bytes);
  } else {
    c.json = bytes;
  }
  Json doc;
  try {
    doc = Json::parse(c.json.begin(), c.json.end());
  } catch (const Json::parse_error& e) {
    throw MeshError(path, std::string(glb ? "its JSON chunk" : "it") + " is not valid JSON (at byte " +
                              std::to_string(e.byte) + ")");
  } catch (const Json::exception&) {  // out_of_range: a number past double (1e400)
    throw MeshError(path, std::string(glb ? "its JSON chunk" : "it") + " holds a number too large for a double");
  }
  GltfCheck(path, doc, c.bin, bytes.size()).run();
}

}  // namespace atlas
