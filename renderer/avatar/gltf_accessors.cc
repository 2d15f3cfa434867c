#include "renderer/avatar/gltf_accessors.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "renderer/avatar/gltf_io.h"

namespace sfsat {
namespace {

// One component at `p`.
double ComponentValue(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const int8_t v = static_cast<int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
  return 0.0;
}

}  // namespace

Status GltfAccessorReader::Read(int accessor_index, const std::string& where,
                                std::vector<double>* out, int* components) const {
  if (accessor_index < 0 || accessor_index >= static_cast<int>(model_.accessors.size()))
    return Error(where, "accessor " + std::to_string(accessor_index) + " does not exist");
  const tinygltf::Accessor& a = model_.accessors[accessor_index];
  const std::string w = where + " (accessor " + std::to_string(accessor_index) + ")";
  const int nc = tinygltf::GetNumComponentsInType(a.type);
  const int cs = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (nc <= 0 || cs <= 0) return Error(w, "unsupported type or componentType");
  *components = nc;
  if (a.count > kMaxGltfAccessorElements) {
    return Error(w, "count " + std::to_string(a.count) + " exceeds the limit of " +
                        std::to_string(kMaxGltfAccessorElements) + " elements");
  }
  if (a.sparse.isSparse && (a.sparse.count < 0 || static_cast<size_t>(a.sparse.count) > a.count)) {
    return Error(w, "sparse count " + std::to_string(a.sparse.count) +
                        " is not in [0, count = " + std::to_string(a.count) + "]");
  }
  if (a.bufferView >= 0) {
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
      return Error(w, "bufferView " + std::to_string(a.bufferView) + " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      return Error(w, "buffer " + std::to_string(view.buffer) + " does not exist");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const size_t stride = view.byteStride > 0 ? view.byteStride : static_cast<size_t>(nc * cs);
    const size_t start = view.byteOffset + a.byteOffset;
    if (a.count > 0) {
      // count <= 2^24, so the end cannot overflow; the view's own end is checked
      // against the buffer as well.
      const size_t end = start + stride * (a.count - 1) + nc * cs;
      const size_t view_end = view.byteOffset + view.byteLength;
      if (end > view_end || view_end > data.size() || end > data.size()) {
        return Error(w, "data runs past the end of its bufferView/buffer (" +
                            std::to_string(a.count) + " elements of stride " +
                            std::to_string(stride) + " bytes from byte " + std::to_string(start) +
                            ", bufferView ends at " + std::to_string(view_end) + ", buffer holds " +
                            std::to_string(data.size()) + ")");
      }
    }
  }
  out->assign(a.count * nc, 0.0);
  if (a.bufferView >= 0) {
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const size_t stride = view.byteStride > 0 ? view.byteStride : static_cast<size_t>(nc * cs);
    const size_t start = view.byteOffset + a.byteOffset;
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = data.data() + start + i * stride;
      for (int c = 0; c < nc; ++c)
        (*out)[i * nc + c] = ComponentValue(p + c * cs, a.componentType, a.normalized);
    }
  }
  if (a.sparse.isSparse) {
    std::vector<double> indices, values;
    SFSAT_RETURN_IF_ERROR(ReadPacked(a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                                     a.sparse.indices.componentType, 1, a.sparse.count, false,
                                     w + " sparse indices", &indices));
    SFSAT_RETURN_IF_ERROR(ReadPacked(a.sparse.values.bufferView, a.sparse.values.byteOffset,
                                     a.componentType, nc, a.sparse.count, a.normalized,
                                     w + " sparse values", &values));
    for (int i = 0; i < a.sparse.count; ++i) {
      const size_t target = static_cast<size_t>(indices[i]);
      if (target >= a.count) return Error(w, "sparse index out of range");
      for (int c = 0; c < nc; ++c) (*out)[target * nc + c] = values[i * nc + c];
    }
  }
  return Status::Ok();
}

Status GltfAccessorReader::ReadPacked(int view_index, size_t offset, int type, int nc, int count,
                                      bool normalized, const std::string& where,
                                      std::vector<double>* out) const {
  const int cs = tinygltf::GetComponentSizeInBytes(type);
  if (cs <= 0) return Error(where, "unsupported componentType");
  if (view_index < 0 || view_index >= static_cast<int>(model_.bufferViews.size()))
    return Error(where, "bufferView " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model_.bufferViews[view_index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
    return Error(where, "buffer does not exist");
  const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
  const size_t start = view.byteOffset + offset;
  const size_t end = start + static_cast<size_t>(count) * nc * cs;
  if (end > data.size() || end > view.byteOffset + view.byteLength)
    return Error(where, "data runs past the end of its bufferView/buffer");
  out->resize(static_cast<size_t>(count) * nc);
  for (size_t i = 0; i < out->size(); ++i)
    (*out)[i] = ComponentValue(data.data() + start + i * cs, type, normalized);
  return Status::Ok();
}

}  // namespace sfsat
