#include "graph/graph.h"

#include <algorithm>
#include <queue>
#include <sstream>

#include "core/error.h"

namespace strata::graph {

// ---- building ---------------------------------------------------------------------------

uint32_t Graph::addResource(Resource r) {
  compiled_ = false;
  resources_.push_back(std::move(r));
  return static_cast<uint32_t>(resources_.size() - 1);
}

ImageHandle Graph::createImage(const std::string& name, const ImageDesc& desc) {
  Resource r;
  r.name = name;
  r.type = ResourceType::Image;
  r.image = desc;
  return ImageHandle{addResource(std::move(r))};
}

BufferHandle Graph::createBuffer(const std::string& name, const BufferDesc& desc) {
  Resource r;
  r.name = name;
  r.type = ResourceType::Buffer;
  r.buffer = desc;
  return BufferHandle{addResource(std::move(r))};
}

ImageHandle Graph::importImage(const std::string& name, const ImageDesc& desc, ImportState state) {
  ImageHandle h = createImage(name, desc);
  resources_[h.index].imported = true;
  resources_[h.index].importState = state;
  return h;
}

BufferHandle Graph::importBuffer(const std::string& name, const BufferDesc& desc, ImportState state) {
  BufferHandle h = createBuffer(name, desc);
  resources_[h.index].imported = true;
  resources_[h.index].importState = state;
  return h;
}

void Graph::releaseAs(ImageHandle h, Access a) {
  Resource& r = resources_.at(h.index);
  if (r.type != ResourceType::Image || !r.imported)
    throw Error("render graph: releaseAs('" + r.name + "'): only an imported image can be released");
  if (a >= Access::Count) throw Error("render graph: releaseAs('" + r.name + "'): no such access");
  compiled_ = false;
  r.finalAccess = a;
  r.output = true;
}

void Graph::releaseAs(BufferHandle h, Access a) {
  Resource& r = resources_.at(h.index);
  if (r.type != ResourceType::Buffer || !r.imported)
    throw Error("render graph: releaseAs('" + r.name + "'): only an imported buffer can be released");
  if (a >= Access::Count) throw Error("render graph: releaseAs('" + r.name + "'): no such access");
  compiled_ = false;
  r.finalAccess = a;
  r.output = true;
}

uint32_t Graph::beginPass(const std::string& name) {
  compiled_ = false;
  for (const Pass& p : passes_)
    if (p.name == name) throw Error("render graph: two passes are named '" + name + "'");
  passes_.push_back(Pass{});
  passes_.back().name = name;
  return static_cast<uint32_t>(passes_.size() - 1);
}

const Pass* Graph::findPass(const std::string& name) const {
  for (const Pass& p : passes_)
    if (p.name == name) return &p;
  return nullptr;
}

void PassBuilder::declare(uint32_t resource, Access a, bool expectWrite) {
  Pass& pass = graph_.passes_[pass_];
  if (resource >= graph_.resources_.size())
    throw Error("render graph: pass '" + pass.name + "' uses an invalid resource handle");
  if (isWrite(a) != expectWrite)
    throw Error("render graph: pass '" + pass.name + "' declares access '" + std::string(accessInfo(a).name) +
                "' as a " + (expectWrite ? "write" : "read"));
  for (const ResourceAccess& ra : pass.accesses)
    if (ra.resource == resource)
      throw Error("render graph: pass '" + pass.name + "' declares resource '" + graph_.resources_[resource].name +
                  "' twice (use one read-write access kind)");
  pass.accesses.push_back({resource, a});
}

ImageHandle PassBuilder::read(ImageHandle h, Access a) {
  declare(h.index, a, false);
  return h;
}
ImageHandle PassBuilder::write(ImageHandle h, Access a) {
  declare(h.index, a, true);
  return h;
}
BufferHandle PassBuilder::read(BufferHandle h, Access a) {
  declare(h.index, a, false);
  return h;
}
BufferHandle PassBuilder::write(BufferHandle h, Access a) {
  declare(h.index, a, true);
  return h;
}
ImageHandle PassBuilder::createImage(const std::string& name, const ImageDesc& desc) {
  return graph_.createImage(name, desc);
}
BufferHandle PassBuilder::createBuffer(const std::string& name, const BufferDesc& desc) {
  return graph_.createBuffer(name, desc);
}
void PassBuilder::sideEffect() { graph_.passes_[pass_].sideEffect = true; }

void PassBuilder::conditionalOn(BufferHandle h, uint64_t offset) {
  Pass& pass = graph_.passes_[pass_];
  if (h.index >= graph_.resources_.size() || graph_.resources_[h.index].type != ResourceType::Buffer)
    throw Error("render graph: pass '" + pass.name + "' is conditional on an invalid buffer handle");
  const Resource& res = graph_.resources_[h.index];
  const ResourceAccess* declared = nullptr;
  for (const ResourceAccess& ra : pass.accesses)
    if (ra.resource == h.index) declared = &ra;
  if (!declared || (accessInfo(declared->access).stages & VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT) == 0)
    throw Error("render graph: pass '" + pass.name + "' is conditional on '" + res.name +
                "' without declaring it with a conditional-rendering access kind");
  if (offset % 4 != 0 || offset + 4 > res.buffer.size)
    throw Error("render graph: pass '" + pass.name + "' is conditional on word offset " + std::to_string(offset) +
                " of '" + res.name + "' (" + std::to_string(res.buffer.size) +
                " bytes): not an aligned word inside it");
  if (pass.predicate.valid())
    throw Error("render graph: pass '" + pass.name + "' is conditional twice (conditional rendering does not nest)");
  pass.predicate = PassPredicate{h.index, offset};
}

// ---- compiling --------------------------------------------------------------------------

namespace {

// Synchronisation state of one resource while walking the passes in order.
struct SyncState {
  VkPipelineStageFlags2 writeStages = VK_PIPELINE_STAGE_2_NONE;  // the last write
  VkAccessFlags2 writeAccess = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 syncedStages = VK_PIPELINE_STAGE_2_NONE;  // already ordered after it
  VkAccessFlags2 syncedAccess = VK_ACCESS_2_NONE;                 // and made visible to
  VkPipelineStageFlags2 readStages = VK_PIPELINE_STAGE_2_NONE;    // reads since the last write
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

bool readsContents(Access a) {
  // Write-only kinds replace the contents; all others (read-write included) depend on them.
  switch (a) {
    case Access::ColorAttachmentWrite:
    case Access::StorageWriteFragment:
    case Access::StorageWriteCompute:
    case Access::TransferDst:
      return false;
    default:
      return true;
  }
}

}  // namespace

void Graph::compile() {
  const uint32_t nPasses = static_cast<uint32_t>(passes_.size());
  std::vector<std::vector<uint32_t>> producers(nPasses);

  // 1. Dependencies, in declaration order: a pass follows the last writer of every resource
  // it touches (read after write, write after write) and, when it writes, every reader since
  // that writer (write after read). Only read-after-write edges keep a producer alive.
  {
    std::vector<int64_t> lastWriter(resources_.size(), -1);
    std::vector<std::vector<uint32_t>> readersSinceWrite(resources_.size());
    for (uint32_t p = 0; p < nPasses; ++p) {
      Pass& pass = passes_[p];
      pass.dependsOn.clear();
      for (const ResourceAccess& ra : pass.accesses) {
        const Resource& res = resources_[ra.resource];
        const int64_t w = lastWriter[ra.resource];
        if (readsContents(ra.access)) {
          if (w >= 0)
            producers[p].push_back(static_cast<uint32_t>(w));
          else if (!res.imported && !isWrite(ra.access))
            throw Error("render graph: pass '" + pass.name + "' reads '" + res.name +
                        "', which no earlier pass writes and which is not imported");
        }
        if (w >= 0) pass.dependsOn.push_back(static_cast<uint32_t>(w));
        if (isWrite(ra.access)) {
          for (uint32_t r : readersSinceWrite[ra.resource])
            if (r != p) pass.dependsOn.push_back(r);
          readersSinceWrite[ra.resource].clear();
          lastWriter[ra.resource] = p;
        } else {
          readersSinceWrite[ra.resource].push_back(p);
        }
      }
      std::sort(pass.dependsOn.begin(), pass.dependsOn.end());
      pass.dependsOn.erase(std::unique(pass.dependsOn.begin(), pass.dependsOn.end()), pass.dependsOn.end());
    }
  }

  // 2. Culling: everything a root needs, through read-after-write edges.
  {
    std::vector<uint32_t> work;
    for (uint32_t p = 0; p < nPasses; ++p) {
      Pass& pass = passes_[p];
      pass.culled = true;
      bool root = pass.sideEffect;
      for (const ResourceAccess& ra : pass.accesses) {
        const Resource& res = resources_[ra.resource];
        if (isWrite(ra.access) && (res.imported || res.output)) root = true;
      }
      if (root) work.push_back(p);
    }
    while (!work.empty()) {
      const uint32_t p = work.back();
      work.pop_back();
      if (!passes_[p].culled) continue;
      passes_[p].culled = false;
      for (uint32_t q : producers[p])
        if (passes_[q].culled) work.push_back(q);
    }
  }

  // 3. Order: Kahn's algorithm over the live passes, ties broken by declaration order.
  order_.clear();
  {
    std::vector<uint32_t> indegree(nPasses, 0);
    std::vector<std::vector<uint32_t>> successors(nPasses);
    for (uint32_t p = 0; p < nPasses; ++p) {
      if (passes_[p].culled) continue;
      for (uint32_t q : passes_[p].dependsOn) {
        if (passes_[q].culled) continue;
        successors[q].push_back(p);
        ++indegree[p];
      }
    }
    std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
    for (uint32_t p = 0; p < nPasses; ++p)
      if (!passes_[p].culled && indegree[p] == 0) ready.push(p);
    while (!ready.empty()) {
      const uint32_t p = ready.top();
      ready.pop();
      order_.push_back(p);
      for (uint32_t s : successors[p])
        if (--indegree[s] == 0) ready.push(s);
    }
  }

  // 4. Barriers and usages, walking the live passes in order.
  std::vector<SyncState> state(resources_.size());
  for (size_t r = 0; r < resources_.size(); ++r) {
    Resource& res = resources_[r];
    res.used = false;
    res.imageUsage = 0;
    res.bufferUsage = 0;
    if (res.imported && res.importState.undefined) {
      // Contents discarded, but an external wait (acquire) may cover some stages: chain to it.
      state[r].writeStages = res.importState.externalStages;
    } else if (res.imported) {
      const AccessInfo& info = accessInfo(res.importState.lastAccess);
      if (info.writes) {
        state[r].writeStages = info.stages;
        state[r].writeAccess = info.access;
      } else {
        state[r].readStages = info.stages;
      }
      state[r].layout = res.type == ResourceType::Image ? info.layout : VK_IMAGE_LAYOUT_UNDEFINED;
    }
  }
  for (Pass& pass : passes_) pass.barriers.clear();
  for (uint32_t p : order_) {
    Pass& pass = passes_[p];
    for (const ResourceAccess& ra : pass.accesses) {
      Resource& res = resources_[ra.resource];
      const AccessInfo& info = accessInfo(ra.access);
      SyncState& s = state[ra.resource];
      res.used = true;
      res.imageUsage |= info.imageUsage;
      res.bufferUsage |= info.bufferUsage;

      const bool image = res.type == ResourceType::Image;
      const VkImageLayout newLayout = image ? info.layout : VK_IMAGE_LAYOUT_UNDEFINED;
      const bool transition = image && s.layout != newLayout;
      const bool afterWrite = s.writeStages != VK_PIPELINE_STAGE_2_NONE;
      const bool unsynced = (info.stages & ~s.syncedStages) != 0 || (info.access & ~s.syncedAccess) != 0;
      Barrier b{ra.resource,      VK_PIPELINE_STAGE_2_NONE,
                VK_ACCESS_2_NONE, info.stages,
                info.access,      image ? s.layout : VK_IMAGE_LAYOUT_UNDEFINED,
                newLayout};
      bool need = false;
      if (transition || info.writes) {
        // A layout change or a write waits for the reads since the last write (they were
        // ordered after it, so the chain covers it too) or, with no reads, for the write.
        if (s.readStages != VK_PIPELINE_STAGE_2_NONE) {
          b.srcStages = s.readStages;
        } else {
          b.srcStages = s.writeStages;
          b.srcAccess = s.writeAccess;
        }
        need = transition || b.srcStages != VK_PIPELINE_STAGE_2_NONE;
        if (b.srcAccess == VK_ACCESS_2_NONE && !transition) b.dstAccess = VK_ACCESS_2_NONE;  // WAR: execution only
      } else if (afterWrite && unsynced) {
        // Read after write, in a stage the write has not been made visible to yet.
        b.srcStages = s.writeStages;
        b.srcAccess = s.writeAccess;
        need = true;
      }
      if (need) pass.barriers.push_back(b);

      if (info.writes) {
        s.writeStages = info.stages;
        s.writeAccess = info.access;
        s.syncedStages = VK_PIPELINE_STAGE_2_NONE;
        s.syncedAccess = VK_ACCESS_2_NONE;
        s.readStages = VK_PIPELINE_STAGE_2_NONE;
      } else {
        if (need) {
          s.syncedStages |= info.stages;
          s.syncedAccess |= info.access;
        }
        s.readStages |= info.stages;
      }
      if (image) s.layout = newLayout;
    }
  }

  // 5. Releases: each released resource goes from its last state to the access (an image:
  // and the layout) of its final access kind (after every pass; the previous accesses are
  // the source scope).
  finalBarriers_.clear();
  for (uint32_t r = 0; r < resources_.size(); ++r) {
    const Resource& res = resources_[r];
    if (res.finalAccess == Access::Count) continue;
    const AccessInfo& info = accessInfo(res.finalAccess);
    const SyncState& s = state[r];
    Barrier b{r, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, info.stages, info.access, s.layout, info.layout};
    if (s.readStages != VK_PIPELINE_STAGE_2_NONE) {
      b.srcStages = s.readStages;  // the reads were ordered after the last write
    } else {
      b.srcStages = s.writeStages;
      b.srcAccess = s.writeAccess;
    }
    if (b.oldLayout != b.newLayout || b.srcStages != VK_PIPELINE_STAGE_2_NONE) finalBarriers_.push_back(b);
  }
  compiled_ = true;
}

// ---- Graphviz ---------------------------------------------------------------------------

std::string Graph::toDot() const {
  auto escape = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out;
  };
  std::ostringstream o;
  o << "digraph strata {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  for (size_t r = 0; r < resources_.size(); ++r) {
    const Resource& res = resources_[r];
    o << "  r" << r << " [shape=ellipse, label=\"" << escape(res.name);
    if (res.type == ResourceType::Image)
      o << "\\n" << res.image.width << "x" << res.image.height;
    else
      o << "\\n" << res.buffer.size << " B";
    if (res.imported) o << "\\n(imported)";
    if (res.output) o << "\\n(output)";
    o << "\"" << (res.imported ? ", style=bold" : "") << "];\n";
  }
  for (size_t p = 0; p < passes_.size(); ++p) {
    const Pass& pass = passes_[p];
    const bool culled = compiled_ && pass.culled;
    o << "  p" << p << " [shape=box, label=\"" << escape(pass.name);
    if (culled) o << "\\n(culled)";
    if (pass.sideEffect) o << "\\n(side effect)";
    if (pass.predicate.valid())
      o << "\\n(if " << escape(resources_[pass.predicate.resource].name) << " @" << pass.predicate.offset << ")";
    o << "\""
      << (culled ? ", style=\"dashed,filled\", fillcolor=gray85, fontcolor=gray40"
                 : ", style=filled, fillcolor=lightblue")
      << "];\n";
    for (const ResourceAccess& ra : pass.accesses) {
      const std::string label(accessInfo(ra.access).name);
      if (isWrite(ra.access))
        o << "  p" << p << " -> r" << ra.resource << " [label=\"" << label << "\"" << (culled ? ", style=dashed" : "")
          << "];\n";
      if (!isWrite(ra.access) || readsContents(ra.access))
        o << "  r" << ra.resource << " -> p" << p << " [label=\"" << label << "\"" << (culled ? ", style=dashed" : "")
          << "];\n";
    }
  }
  o << "}\n";
  return o.str();
}

}  // namespace strata::graph
