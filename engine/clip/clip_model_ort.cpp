// ClipModel through ONNX Runtime's C++ API (built when scripts/setup.sh installed it).
#include <algorithm>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <onnxruntime_cxx_api.h>

#include "engine/clip/clip_model.h"

namespace atlas {
namespace {

/// One tensor of a model's signature.
struct Port {
  std::string name;
  ONNXTensorElementDataType type = ONNX_TENSOR_ELEMENT_DATA_TYPE_UNDEFINED;
  std::vector<int64_t> shape;  ///< -1 for a symbolic dimension
};

const char* type_name(ONNXTensorElementDataType t) {
  switch (t) {
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT:
      return "float";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT16:
      return "float16";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_DOUBLE:
      return "double";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_INT64:
      return "int64";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_INT32:
      return "int32";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_INT8:
      return "int8";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_UINT8:
      return "uint8";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_BOOL:
      return "bool";
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_STRING:
      return "string";
    default:
      return "other";
  }
}

std::string describe_ports(const std::vector<Port>& ports) {
  std::ostringstream s;
  for (size_t i = 0; i < ports.size(); ++i) {
    s << (i ? ", " : "") << ports[i].name << " " << type_name(ports[i].type) << " [";
    for (size_t d = 0; d < ports[i].shape.size(); ++d) {
      s << (d ? "," : "");
      if (ports[i].shape[d] < 0)
        s << "N";
      else
        s << ports[i].shape[d];
    }
    s << "]";
  }
  return ports.empty() ? "none" : s.str();
}

Ort::Env& environment() {
  static Ort::Env env(ORT_LOGGING_LEVEL_ERROR, "atlas-bench");
  return env;
}

/// A loaded session and its signature.
struct Model {
  std::string path;
  std::unique_ptr<Ort::Session> session;
  std::vector<Port> inputs, outputs;

  Model(const std::string& file, const ClipModelOptions& o) : path(file) {
    Ort::SessionOptions options;
    options.SetIntraOpNumThreads(std::max(1, o.threads));
    options.SetInterOpNumThreads(1);
    options.SetExecutionMode(ExecutionMode::ORT_SEQUENTIAL);
    options.SetDeterministicCompute(true);
    try {
      session = std::make_unique<Ort::Session>(environment(), file.c_str(), options);
    } catch (const Ort::Exception& e) {
      throw std::runtime_error(file + ": ONNX Runtime cannot load the model: " + e.what());
    }
    Ort::AllocatorWithDefaultOptions allocator;
    auto port = [&](Ort::TypeInfo info, std::string name) {
      Port p{std::move(name), ONNX_TENSOR_ELEMENT_DATA_TYPE_UNDEFINED, {}};
      if (info.GetONNXType() == ONNX_TYPE_TENSOR) {
        auto tensor = info.GetTensorTypeAndShapeInfo();
        p.type = tensor.GetElementType();
        p.shape = tensor.GetShape();
      }
      return p;
    };
    for (size_t i = 0; i < session->GetInputCount(); ++i)
      inputs.push_back(port(session->GetInputTypeInfo(i), session->GetInputNameAllocated(i, allocator).get()));
    for (size_t i = 0; i < session->GetOutputCount(); ++i)
      outputs.push_back(port(session->GetOutputTypeInfo(i), session->GetOutputNameAllocated(i, allocator).get()));
  }

  const Port* input(const std::string& name) const {
    for (const Port& p : inputs)
      if (p.name == name) return &p;
    return nullptr;
  }
  const Port* output(const std::string& name) const {
    for (const Port& p : outputs)
      if (p.name == name) return &p;
    return nullptr;
  }
  std::string signature() const {
    return "inputs: " + describe_ports(inputs) + "; outputs: " + describe_ports(outputs);
  }
};

bool is_int(const Port& p) {
  return p.type == ONNX_TENSOR_ELEMENT_DATA_TYPE_INT64 || p.type == ONNX_TENSOR_ELEMENT_DATA_TYPE_INT32;
}
bool is_embedding(const Port& p) { return p.type == ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT && p.shape.size() == 2; }
bool is_pixels(const Port& p) {
  return p.type == ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT && p.shape.size() == 4 && (p.shape[1] == 3 || p.shape[1] < 0);
}
bool is_tokens(const Port& p) { return is_int(p) && p.shape.size() == 2 && (p.shape[1] == 77 || p.shape[1] < 0); }

/// The first output that is a float [N, D], preferring `name`.
const Port* embedding_output(const Model& m, const std::string& name) {
  if (const Port* p = m.output(name); p && is_embedding(*p)) return p;
  for (const Port& p : m.outputs)
    if (is_embedding(p)) return &p;
  return nullptr;
}

const char* kLayouts =
    "separate encoders (image: float [N,3,S,S] -> float [N,D]; text: int64 or int32 [N,77] -> float [N,D]) "
    "or one combined model (inputs input_ids, attention_mask, pixel_values; outputs text_embeds, image_embeds)";

[[noreturn]] void refuse(const Model& m, const std::string& why) {
  throw std::invalid_argument(m.path + ": " + why + "; a CLIP model needs " + kLayouts + "; this one has " +
                              m.signature());
}

int image_side(const Model& m, const Port& p) {
  if (p.shape[2] <= 0 || p.shape[3] <= 0 || p.shape[2] != p.shape[3])
    refuse(m, "its image input " + p.name + " has no fixed square size S");
  return int(p.shape[2]);
}

template <class T>
Ort::Value tensor(T* data, size_t count, const std::vector<int64_t>& shape) {
  static const Ort::MemoryInfo memory = Ort::MemoryInfo::CreateCpu(OrtArenaAllocator, OrtMemTypeDefault);
  return Ort::Value::CreateTensor<T>(memory, data, count, shape.data(), shape.size());
}

std::vector<std::vector<float>> rows_of(Ort::Value& v, const std::string& path, const std::string& name) {
  auto info = v.GetTensorTypeAndShapeInfo();
  const std::vector<int64_t> shape = info.GetShape();
  if (shape.size() != 2 || info.GetElementType() != ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT)
    throw std::runtime_error(path + ": output " + name + " is not a float [N,D] tensor");
  const float* data = v.GetTensorData<float>();
  std::vector<std::vector<float>> rows(static_cast<size_t>(shape[0]));
  for (int64_t r = 0; r < shape[0]; ++r) rows[size_t(r)].assign(data + r * shape[1], data + (r + 1) * shape[1]);
  return rows;
}

}  // namespace

bool clip_runtime_built() { return true; }

std::string clip_runtime_version() { return Ort::GetVersionString(); }

struct ClipModel::Impl {
  bool combined = false;
  std::unique_ptr<Model> image, text;  // the same model twice when combined
  const Port* pixels = nullptr;
  const Port* tokens = nullptr;
  const Port* mask = nullptr;  // combined only
  const Port* image_out = nullptr;
  const Port* text_out = nullptr;
  int side = 0;

  /// Runs `m` on the given inputs and returns the named output as rows.
  std::vector<std::vector<float>> run(const Model& m, std::vector<const char*> in_names, std::vector<Ort::Value>& in,
                                      const Port& out) const {
    const char* out_name = out.name.c_str();
    try {
      auto result = m.session->Run(Ort::RunOptions{nullptr}, in_names.data(), in.data(), in.size(), &out_name, 1);
      return rows_of(result[0], m.path, out.name);
    } catch (const Ort::Exception& e) {
      throw std::runtime_error(m.path + ": ONNX Runtime failed: " + e.what());
    }
  }

  /// The token ids as the text input's element type, and the mask (1 up to the end token).
  void text_inputs(const std::vector<int64_t>& ids, std::vector<int64_t>& ids64, std::vector<int32_t>& ids32,
                   std::vector<int64_t>& mask64, std::vector<int32_t>& mask32) const {
    ids64 = ids;
    ids32.assign(ids.begin(), ids.end());
    const auto end = std::max_element(ids.begin(), ids.end());
    mask64.assign(ids.size(), 0);
    for (auto it = ids.begin(); it <= end; ++it) mask64[size_t(it - ids.begin())] = 1;
    mask32.assign(mask64.begin(), mask64.end());
  }

  std::vector<std::vector<float>> call(const std::vector<int64_t>& ids, const float* images, int n) const {
    std::vector<int64_t> ids64, mask64;
    std::vector<int32_t> ids32, mask32;
    text_inputs(ids, ids64, ids32, mask64, mask32);
    const std::vector<int64_t> text_shape{1, int64_t(ids.size())};
    auto ints = [&](const Port& p, std::vector<int64_t>& v64, std::vector<int32_t>& v32) {
      return p.type == ONNX_TENSOR_ELEMENT_DATA_TYPE_INT64 ? tensor<int64_t>(v64.data(), v64.size(), text_shape)
                                                           : tensor<int32_t>(v32.data(), v32.size(), text_shape);
    };
    const size_t plane = size_t(3) * side * side;
    std::vector<float> blank;
    if (n == 0) blank.assign(plane, 0.f);
    float* pix = n == 0 ? blank.data() : const_cast<float*>(images);
    const std::vector<int64_t> image_shape{n == 0 ? 1 : n, 3, side, side};
    std::vector<Ort::Value> in;
    std::vector<const char*> names;
    if (combined) {
      in.push_back(ints(*tokens, ids64, ids32)), names.push_back(tokens->name.c_str());
      if (mask) in.push_back(ints(*mask, mask64, mask32)), names.push_back(mask->name.c_str());
      in.push_back(tensor<float>(pix, plane * size_t(image_shape[0]), image_shape)),
          names.push_back(pixels->name.c_str());
      return run(*image, names, in, n == 0 ? *text_out : *image_out);
    }
    if (n == 0) {
      in.push_back(ints(*tokens, ids64, ids32)), names.push_back(tokens->name.c_str());
      return run(*text, names, in, *text_out);
    }
    in.push_back(tensor<float>(pix, plane * size_t(n), image_shape)), names.push_back(pixels->name.c_str());
    return run(*image, names, in, *image_out);
  }
};

ClipModel::ClipModel(const ClipModelFiles& files, const ClipModelOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!files.combined.empty()) {
    if (!files.image.empty() || !files.text.empty())
      throw std::invalid_argument("give either one combined CLIP model or an image and a text model, not both");
    m.combined = true;
    m.image = std::make_unique<Model>(files.combined, options);
    const Model& c = *m.image;
    m.tokens = c.input("input_ids");
    m.mask = c.input("attention_mask");
    m.pixels = c.input("pixel_values");
    m.text_out = c.output("text_embeds");
    m.image_out = c.output("image_embeds");
    if (!m.tokens || !m.pixels || !m.text_out || !m.image_out)
      refuse(c, "it is not a combined model (input_ids, pixel_values -> text_embeds, image_embeds)");
    if (!is_tokens(*m.tokens) || (m.mask && !is_tokens(*m.mask)))
      refuse(c, "input_ids or attention_mask is not int [N,77]");
    if (!is_pixels(*m.pixels)) refuse(c, "pixel_values is not float [N,3,S,S]");
    if (!is_embedding(*m.text_out) || !is_embedding(*m.image_out))
      refuse(c, "text_embeds or image_embeds is not float [N,D]");
    if (c.inputs.size() != (m.mask ? 3u : 2u))
      refuse(c, "it has inputs beyond input_ids, attention_mask, pixel_values");
    m.side = image_side(c, *m.pixels);
    return;
  }
  if (files.image.empty() || files.text.empty())
    throw std::invalid_argument("a CLIP model needs a combined model, or both an image and a text model");
  m.image = std::make_unique<Model>(files.image, options);
  m.text = std::make_unique<Model>(files.text, options);
  const Model& im = *m.image;
  const Model& tx = *m.text;
  if (im.inputs.size() != 1 || !is_pixels(im.inputs[0]))
    refuse(im, "it is not an image encoder (one float [N,3,S,S] input)");
  if (tx.inputs.size() != 1 || !is_tokens(tx.inputs[0])) refuse(tx, "it is not a text encoder (one int [N,77] input)");
  m.pixels = &im.inputs[0];
  m.tokens = &tx.inputs[0];
  m.image_out = embedding_output(im, "image_embeds");
  m.text_out = embedding_output(tx, "text_embeds");
  if (!m.image_out) refuse(im, "it has no float [N,D] output");
  if (!m.text_out) refuse(tx, "it has no float [N,D] output");
  m.side = image_side(im, *m.pixels);
}

ClipModel::~ClipModel() = default;

std::string ClipModel::layout() const { return impl_->combined ? "combined" : "separate"; }

int ClipModel::image_size() const { return impl_->side; }

std::string ClipModel::describe() const {
  const Impl& m = *impl_;
  if (m.combined) return "combined " + m.image->path + " (" + m.image->signature() + ")";
  return "image " + m.image->path + " (" + m.image->signature() + "); text " + m.text->path + " (" +
         m.text->signature() + ")";
}

std::vector<float> ClipModel::embed_text(const std::vector<int64_t>& tokens) const {
  if (tokens.size() != 77) throw std::invalid_argument("CLIP text input: 77 token ids expected");
  auto rows = impl_->call(tokens, nullptr, 0);
  if (rows.size() != 1)
    throw std::runtime_error("CLIP text encoder returned " + std::to_string(rows.size()) + " rows for 1 prompt");
  return rows[0];
}

std::vector<std::vector<float>> ClipModel::embed_images(const float* pixels, int n) const {
  if (n < 1) return {};
  static const std::vector<int64_t> kPlaceholder = [] {  // the combined model's text input, unused here
    std::vector<int64_t> t(77, 0);
    t[0] = 49406, t[1] = 49407;
    return t;
  }();
  auto rows = impl_->call(kPlaceholder, pixels, n);
  if (int(rows.size()) != n)
    throw std::runtime_error("CLIP image encoder returned " + std::to_string(rows.size()) + " rows for " +
                             std::to_string(n) + " images");
  return rows;
}

}  // namespace atlas
