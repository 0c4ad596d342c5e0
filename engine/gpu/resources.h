// Buffers and images with their own device memory. Sizes are checked against the device's
// limits before anything is allocated, and every allocation is accounted in a MemoryAccount
// so a pass (and vkbench) can report the bytes it holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace strata::gpu {

class Context;

/// Bytes held, by whoever owns the account (a pass, a graph, a test).
class MemoryAccount {
 public:
  void add(VkDeviceSize bytes) {
    current_ += bytes;
    if (current_ > peak_) peak_ = current_;
  }
  void remove(VkDeviceSize bytes) { current_ -= bytes; }
  VkDeviceSize current() const { return current_; }
  VkDeviceSize peak() const { return peak_; }

 private:
  VkDeviceSize current_ = 0;
  VkDeviceSize peak_ = 0;
};

enum class MemoryKind { Device, HostVisible };

struct BufferInfo {
  std::string name;
  VkDeviceSize size = 0;
  VkBufferUsageFlags usage = 0;
  MemoryKind memory = MemoryKind::Device;
  /// Storage buffers are bound whole; a storage buffer larger than maxStorageBufferRange is
  /// refused unless the caller binds it as ranges (see Buffer::rangeBytes).
  bool splitStorageBinding = false;
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& ctx, const BufferInfo& info, MemoryAccount* account = nullptr);
  ~Buffer();
  Buffer(Buffer&& o) noexcept;
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  VkDeviceSize allocatedBytes() const { return allocated_; }
  const std::string& name() const { return name_; }
  /// Host pointer for HostVisible buffers (persistently mapped, coherent).
  void* mapped() const { return mapped_; }
  /// Writes `bytes` at `offset`: directly when host visible, through a staging copy otherwise.
  void upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  /// Reads the whole buffer back (staging copy for device-local memory).
  std::vector<uint8_t> download() const;
  /// Bytes of each full binding range for elements of `elementSize` bytes: a multiple of the
  /// element and of minStorageBufferOffsetAlignment, within maxStorageBufferRange (a split
  /// buffer is bound as ranges of this size, FragmentCapture's node pool).
  static VkDeviceSize rangeBytes(const Context& ctx, VkDeviceSize elementSize);

 private:
  void release();
  Context* ctx_ = nullptr;
  MemoryAccount* account_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  VkDeviceSize allocated_ = 0;
  void* mapped_ = nullptr;
  std::string name_;
};

struct ImageInfo {
  std::string name;
  uint32_t width = 0;
  uint32_t height = 0;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkImageUsageFlags usage = 0;
};

class Image {
 public:
  Image() = default;
  Image(Context& ctx, const ImageInfo& info, MemoryAccount* account = nullptr);
  ~Image();
  Image(Image&& o) noexcept;
  Image& operator=(Image&& o) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkFormat format() const { return format_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  VkImageAspectFlags aspect() const { return aspect_; }
  VkDeviceSize allocatedBytes() const { return allocated_; }

 private:
  void release();
  Context* ctx_ = nullptr;
  MemoryAccount* account_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkImageAspectFlags aspect_ = 0;
  uint32_t width_ = 0, height_ = 0;
  VkDeviceSize allocated_ = 0;
};

/// Buffers and images alive in the process and the device memory bound to them (every
/// Buffer and Image counts, accounted or not): a leak check for code that frees a method's
/// resources and builds another (strata-view's method switch).
struct LiveResources {
  int64_t buffers = 0;
  int64_t images = 0;
  uint64_t bytes = 0;
  friend bool operator==(const LiveResources&, const LiveResources&) = default;
};
LiveResources liveResources();

bool isDepthFormat(VkFormat f);
/// Bytes per texel of the colour formats the engine uses (throws for others).
uint32_t texelSize(VkFormat f);

}  // namespace strata::gpu
