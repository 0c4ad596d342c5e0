#include "gpu/resources.h"

#include <atomic>
#include <cstring>
#include <utility>

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace strata::gpu {
namespace {

// Every live Buffer and Image of the process (see liveResources()).
std::atomic<int64_t> gLiveBuffers{0}, gLiveImages{0};
std::atomic<uint64_t> gLiveBytes{0};

std::string mib(VkDeviceSize b) { return std::to_string(b / (1024.0 * 1024.0)).substr(0, 7) + " MiB"; }

VkDeviceMemory allocate(Context& ctx, const VkMemoryRequirements& req, MemoryKind kind, const std::string& name) {
  const VkMemoryPropertyFlags flags = kind == MemoryKind::HostVisible
                                          ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                          : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, flags);
  VkDeviceMemory mem = VK_NULL_HANDLE;
  VkResult r = vkAllocateMemory(ctx.device(), &ai, nullptr, &mem);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw DeviceLimitError("'" + name + "': out of memory allocating " + mib(req.size));
  VK_CHECK(r);
  return mem;
}

}  // namespace

Buffer::Buffer(Context& ctx, const BufferInfo& info, MemoryAccount* account)
    : ctx_(&ctx), account_(account), size_(info.size), name_(info.name) {
  if (info.size == 0) throw Error("buffer '" + info.name + "': size 0");
  const VkDeviceSize maxRange = ctx.limits().maxStorageBufferRange;
  if ((info.usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) && info.size > maxRange && !info.splitStorageBinding)
    throw DeviceLimitError("storage buffer '" + info.name + "' needs " + mib(info.size) +
                           ", over the device limit maxStorageBufferRange = " + mib(maxRange) +
                           " for one binding (bind it as ranges, or use less memory)");
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = info.size;
  bci.usage = info.usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(ctx.device(), &bci, nullptr, &buffer_));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  try {
    memory_ = allocate(ctx, req, info.memory, info.name);
  } catch (...) {
    vkDestroyBuffer(ctx.device(), buffer_, nullptr);
    buffer_ = VK_NULL_HANDLE;
    throw;
  }
  VK_CHECK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));
  allocated_ = req.size;
  if (info.memory == MemoryKind::HostVisible)
    VK_CHECK(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
  ctx.setName(VK_OBJECT_TYPE_BUFFER, reinterpret_cast<uint64_t>(buffer_), info.name);
  if (account_) account_->add(allocated_);
  ++gLiveBuffers;
  gLiveBytes += allocated_;
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
  if (!ctx_) return;
  if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_) {
    vkFreeMemory(ctx_->device(), memory_, nullptr);
    --gLiveBuffers;
    gLiveBytes -= allocated_;
  }
  if (account_) account_->remove(allocated_);
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = std::exchange(o.ctx_, nullptr);
    account_ = o.account_;
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    size_ = o.size_;
    allocated_ = o.allocated_;
    mapped_ = std::exchange(o.mapped_, nullptr);
    name_ = std::move(o.name_);
  }
  return *this;
}

void Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  if (offset + bytes > size_) throw Error("buffer '" + name_ + "': upload past its end");
  if (mapped_) {
    std::memcpy(static_cast<uint8_t*>(mapped_) + offset, data, bytes);
    return;
  }
  Buffer staging(*ctx_, {name_ + ".staging", bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::HostVisible});
  std::memcpy(staging.mapped(), data, bytes);
  ctx_->submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.handle(), buffer_, 1, &region);
  });
}

std::vector<uint8_t> Buffer::download() const {
  std::vector<uint8_t> out(size_);
  if (mapped_) {
    std::memcpy(out.data(), mapped_, size_);
    return out;
  }
  Buffer staging(*ctx_, {name_ + ".staging", size_, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryKind::HostVisible});
  ctx_->submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, size_};
    vkCmdCopyBuffer(cmd, buffer_, staging.handle(), 1, &region);
  });
  std::memcpy(out.data(), staging.mapped(), size_);
  return out;
}

VkDeviceSize Buffer::rangeBytes(const Context& ctx, VkDeviceSize elementSize) {
  // A multiple of both the element size and the offset alignment, within the binding limit.
  const VkDeviceSize maxRange = ctx.limits().maxStorageBufferRange;
  VkDeviceSize unit = ctx.limits().minStorageBufferOffsetAlignment;
  while (unit % elementSize) unit += ctx.limits().minStorageBufferOffsetAlignment;
  return maxRange - maxRange % unit;
}

bool isDepthFormat(VkFormat f) {
  return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D16_UNORM ||
         f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t texelSize(VkFormat f) {
  switch (f) {
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
      return 4;
    case VK_FORMAT_R32G32_UINT:
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R16G16B16A16_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_UINT:
      return 16;
    default:
      throw Error("texelSize: unsupported format " + std::to_string(static_cast<int>(f)));
  }
}

Image::Image(Context& ctx, const ImageInfo& info, MemoryAccount* account)
    : ctx_(&ctx), account_(account), format_(info.format), width_(info.width), height_(info.height) {
  const uint32_t maxDim = ctx.limits().maxImageDimension2D;
  if (info.width == 0 || info.height == 0 || info.width > maxDim || info.height > maxDim)
    throw DeviceLimitError("image '" + info.name + "': size " + std::to_string(info.width) + "x" +
                           std::to_string(info.height) + " is outside 1.." + std::to_string(maxDim) +
                           " (maxImageDimension2D)");
  aspect_ = isDepthFormat(info.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = info.format;
  ici.extent = {info.width, info.height, 1};
  ici.mipLevels = 1;
  ici.arrayLayers = 1;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = info.usage;
  ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageFormatProperties fp;
  VkResult fr = vkGetPhysicalDeviceImageFormatProperties(ctx.physicalDevice(), ici.format, ici.imageType, ici.tiling,
                                                         ici.usage, 0, &fp);
  if (fr == VK_ERROR_FORMAT_NOT_SUPPORTED)
    throw DeviceLimitError("image '" + info.name + "': format " + std::to_string(static_cast<int>(info.format)) +
                           " is not supported with the requested usage on this device");
  VK_CHECK(vkCreateImage(ctx.device(), &ici, nullptr, &image_));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device(), image_, &req);
  memory_ = allocate(ctx, req, MemoryKind::Device, info.name);
  VK_CHECK(vkBindImageMemory(ctx.device(), image_, memory_, 0));
  allocated_ = req.size;
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = image_;
  vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vci.format = info.format;
  vci.subresourceRange = {aspect_, 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(ctx.device(), &vci, nullptr, &view_));
  ctx.setName(VK_OBJECT_TYPE_IMAGE, reinterpret_cast<uint64_t>(image_), info.name);
  if (account_) account_->add(allocated_);
  ++gLiveImages;
  gLiveBytes += allocated_;
}

Image::~Image() { release(); }

void Image::release() {
  if (!ctx_) return;
  if (view_) vkDestroyImageView(ctx_->device(), view_, nullptr);
  if (image_) vkDestroyImage(ctx_->device(), image_, nullptr);
  if (memory_) {
    vkFreeMemory(ctx_->device(), memory_, nullptr);
    --gLiveImages;
    gLiveBytes -= allocated_;
  }
  if (account_) account_->remove(allocated_);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

Image::Image(Image&& o) noexcept { *this = std::move(o); }

Image& Image::operator=(Image&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = std::exchange(o.ctx_, nullptr);
    account_ = o.account_;
    image_ = std::exchange(o.image_, VK_NULL_HANDLE);
    view_ = std::exchange(o.view_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    format_ = o.format_;
    aspect_ = o.aspect_;
    width_ = o.width_;
    height_ = o.height_;
    allocated_ = o.allocated_;
  }
  return *this;
}

LiveResources liveResources() { return {gLiveBuffers.load(), gLiveImages.load(), gLiveBytes.load()}; }

}  // namespace strata::gpu
