#include "subd/split_template.h"

#include <algorithm>
#include <bit>

namespace fdtess {
namespace {

// The cache's fixed size. A template of valence n holds ~(3*16 + 2n+8) rows of ~10 weights
// and a child neighbourhood of ~n+5 quads: a few kilobytes. Below the first split a mesh meets
// one or two topologies per valence and crease state, so a few dozen templates serve it.
constexpr std::size_t kMaxTemplates = 128;
constexpr std::size_t kTableSize = 512;  // a power of two, 4x kMaxTemplates
// About 0.75 MB in all, reserved at once (untouched pages cost no RSS).
constexpr std::size_t kCacheRows = 16 * 1024;
constexpr std::size_t kCacheWeights = 64 * 1024;
constexpr std::size_t kCacheQuads = 4 * 1024;
constexpr std::size_t kCachePoints = 8 * 1024;
constexpr std::size_t kCacheKeyWords = 32 * 1024;

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

// FNV-1a over the key's words.
std::uint64_t hash_words(const std::vector<std::uint32_t>& words) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint32_t w : words) {
    h ^= w;
    h *= 1099511628211ull;
  }
  return h;
}

// The first of [begin, end) with the bits of `w` (-0 and +0 stay apart, as do all the bits),
// or null.
const double* find_bits(const double* begin, const double* end, double w) {
  const auto bits = std::bit_cast<std::uint64_t>(w);
  for (const double* p = begin; p != end; ++p)
    if (std::bit_cast<std::uint64_t>(*p) == bits) return p;
  return nullptr;
}

template <class T>
void append(std::vector<T>& dst, const std::vector<T>& src) {
  dst.insert(dst.end(), src.begin(), src.end());
}

}  // namespace

void TemplateStore::clear() {
  row_begin.clear();
  row_size.clear();
  column.clear();
  weight.clear();
  weight_index.clear();
  palette.clear();
  quads.clear();
  across.clear();
  boundary.clear();
  sharpness.clear();
  point_crease.clear();
  keys.clear();
}

void TemplateStore::reserve(std::size_t rows, std::size_t weights, std::size_t quad_count, std::size_t points,
                            std::size_t key_words) {
  row_begin.reserve(rows);
  row_size.reserve(rows);
  column.reserve(weights);
  weight_index.reserve(weights);
  palette.reserve(kPaletteSize);
  quads.reserve(quad_count);
  across.reserve(quad_count);
  boundary.reserve(quad_count);
  sharpness.reserve(quad_count);
  point_crease.reserve(points);
  keys.reserve(key_words);
}

bool TemplateStore::has_room_for(const TemplateStore& o) const {
  auto fits = [](const auto& a, const auto& b) { return a.size() + b.size() <= a.capacity(); };
  if (!(fits(row_begin, o.row_begin) && fits(column, o.column) && fits(quads, o.quads) &&
        fits(point_crease, o.point_crease) && fits(keys, o.keys)))
    return false;
  // The distinct weights of `o` that the palette lacks, found by search: a palette is small.
  std::array<double, kPaletteSize> fresh;
  std::size_t added = 0;
  for (double w : o.weight) {
    if (find_bits(palette.data(), palette.data() + palette.size(), w) != nullptr ||
        find_bits(fresh.data(), fresh.data() + added, w) != nullptr)
      continue;
    if (palette.size() + added == kPaletteSize) return false;
    fresh[added++] = w;
  }
  return true;
}

int TemplateStore::palette_index(double w) {
  if (const double* p = find_bits(palette.data(), palette.data() + palette.size(), w))
    return static_cast<int>(p - palette.data());
  if (palette.size() == kPaletteSize) return -1;
  palette.push_back(w);
  return static_cast<int>(palette.size() - 1);
}

namespace {

// Each row's weighted sum of the points, its terms in the row's order from zero. `weight_of(e)`
// gives entry e's weight; taking it as a parameter makes one loop for each of the store's forms.
template <class WeightOf>
void weighted_rows(const TemplateStore& store, std::uint32_t first, std::uint32_t count, const Vec3r* points,
                   WeightOf weight_of, Vec3r* out) {
  const std::uint16_t* column = store.column.data();
  for (std::uint32_t r = first; r < first + count; ++r, ++out) {
    const std::uint32_t begin = store.row_begin[r], end = begin + store.row_size[r];
    Vec3r sum{};
    for (std::uint32_t e = begin; e < end; ++e) {
      const Vec3r& p = points[column[e]];
      const double w = weight_of(e);
      sum.x += w * p.x;
      sum.y += w * p.y;
      sum.z += w * p.z;
    }
    *out = sum;
  }
}

}  // namespace

void SplitTemplate::rows(std::uint32_t first, std::uint32_t count, const std::vector<Vec3r>& points,
                         Vec3r* out) const {
  if (!store->weight.empty()) {
    const double* weight = store->weight.data();
    weighted_rows(*store, first, count, points.data(), [weight](std::uint32_t e) { return weight[e]; }, out);
    return;
  }
  const std::uint8_t* index = store->weight_index.data();
  const double* palette = store->palette.data();
  weighted_rows(*store, first, count, points.data(), [index, palette](std::uint32_t e) { return palette[index[e]]; },
                out);
}

void SplitTemplate::child_mesh(int k, const std::vector<Vec3r>& parent_points, LocalMesh& out) const {
  const Child& c = children[k];
  const auto q = store->quads.begin() + c.quads_begin;
  out.quads.assign(q, q + c.quad_count);
  out.across.assign(store->across.begin() + c.quads_begin, store->across.begin() + c.quads_begin + c.quad_count);
  out.boundary.assign(store->boundary.begin() + c.quads_begin,
                      store->boundary.begin() + c.quads_begin + c.quad_count);
  out.sharpness.assign(store->sharpness.begin() + c.quads_begin,
                       store->sharpness.begin() + c.quads_begin + c.quad_count);
  out.point_crease.assign(store->point_crease.begin() + c.points_begin,
                          store->point_crease.begin() + c.points_begin + c.point_count);
  out.points.resize(c.point_count);
  rows(c.first_row, c.point_count, parent_points, out.points.data());
}

void SplitTemplates::make_key(const LocalMesh& mesh, int quad) {
  key_.clear();
  key_.push_back(static_cast<std::uint32_t>(mesh.points.size()));
  key_.push_back(static_cast<std::uint32_t>(quad));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    std::uint32_t border = 0;
    for (int k = 0; k < 4; ++k) {
      key_.push_back(static_cast<std::uint32_t>(mesh.quads[q][k]));
      key_.push_back(bits(mesh.sharpness[q][k]));
      border |= static_cast<std::uint32_t>(mesh.boundary[q][k]) << k;
    }
    key_.push_back(border);
  }
  for (const PointCrease& c : mesh.point_crease) {
    key_.push_back(bits(c.vertex));
    key_.push_back(bits(c.semi_sum));
    key_.push_back(static_cast<std::uint32_t>(c.semi_count));
  }
}

void SplitTemplates::reserve() {
  if (entries_.capacity() != 0) return;
  cache_.reserve(kCacheRows, kCacheWeights, kCacheQuads, kCachePoints, kCacheKeyWords);
  entries_.reserve(kMaxTemplates);
  next_.reserve(kMaxTemplates);
  table_hash_.assign(kTableSize, 0);
  table_entry_.assign(kTableSize, 0);
}

const SplitTemplate* SplitTemplates::find(const LocalMesh& mesh, int quad, const SplitTemplate* parent, int child) {
  const bool cached_parent = parent != nullptr && parent->store == &cache_;
  const std::size_t p = cached_parent ? static_cast<std::size_t>(parent - entries_.data()) : 0;
  if (cached_parent && next_[p][child] >= 0) return &entries_[next_[p][child]];
  const SplitTemplate* t = find(mesh, quad);
  if (cached_parent && t != nullptr && t->store == &cache_) next_[p][child] = static_cast<std::int32_t>(t - entries_.data());
  return t;
}

const SplitTemplate* SplitTemplates::find(const LocalMesh& mesh, int quad) {
  make_key(mesh, quad);
  reserve();
  const std::uint64_t h = hash_words(key_);
  std::size_t slot = h & (kTableSize - 1);
  for (; table_entry_[slot] != 0; slot = (slot + 1) & (kTableSize - 1)) {
    if (table_hash_[slot] != h) continue;
    const SplitTemplate& t = entries_[table_entry_[slot] - 1];
    if (std::equal(key_.begin(), key_.end(), cache_.keys.begin() + t.key_begin,
                   cache_.keys.begin() + t.key_begin + t.key_size) && t.key_size == key_.size())
      return &t;
  }
  if (!build(mesh, quad)) return nullptr;
  if (entries_.size() == kMaxTemplates || !cache_.has_room_for(scratch_)) return &built_;
  const SplitTemplate* stored = store_built();
  table_hash_[slot] = h;
  table_entry_[slot] = static_cast<std::uint32_t>(entries_.size());
  return stored;
}

// Appends the template in scratch_ to the cache, rebasing its offsets.
const SplitTemplate* SplitTemplates::store_built() {
  SplitTemplate t = built_;
  t.store = &cache_;
  const auto rows = static_cast<std::uint32_t>(cache_.row_begin.size());
  const auto weights = static_cast<std::uint32_t>(cache_.column.size());
  const auto quads = static_cast<std::uint32_t>(cache_.quads.size());
  const auto points = static_cast<std::uint32_t>(cache_.point_crease.size());
  for (auto& c : t.children) {
    c.first_row += rows;
    c.quads_begin += quads;
    c.points_begin += points;
  }
  t.key_begin = static_cast<std::uint32_t>(cache_.keys.size());
  for (std::uint32_t b : scratch_.row_begin) cache_.row_begin.push_back(b + weights);
  append(cache_.row_size, scratch_.row_size);
  append(cache_.column, scratch_.column);
  // has_room_for() made sure the palette takes every new weight.
  for (double w : scratch_.weight) cache_.weight_index.push_back(static_cast<std::uint8_t>(cache_.palette_index(w)));
  append(cache_.quads, scratch_.quads);
  append(cache_.across, scratch_.across);
  append(cache_.boundary, scratch_.boundary);
  append(cache_.sharpness, scratch_.sharpness);
  append(cache_.point_crease, scratch_.point_crease);
  append(cache_.keys, scratch_.keys);
  entries_.push_back(t);
  next_.push_back({-1, -1, -1, -1});
  return &entries_.back();
}

// Splits unit points three at a time: input point 3b + c at 1 in coordinate c, all else at 0.
// Coordinate c of each output point is then its weight on input 3b + c.
bool SplitTemplates::build(const LocalMesh& mesh, int quad) {
  const int n = static_cast<int>(mesh.points.size());
  if (n > 65535) return false;  // columns are 16-bit
  scratch_.clear();
  built_ = {};
  built_.store = &scratch_;
  unit_ = mesh;
  std::array<int, 4> child_quad{};
  ControlGrid grid;
  int rows = 0;
  dense_.clear();
  for (int batch = 0; 3 * batch < n; ++batch) {
    std::fill(unit_.points.begin(), unit_.points.end(), Vec3r{});
    for (int c = 0; c < 3 && 3 * batch + c < n; ++c) {
      Vec3r& u = unit_.points[3 * batch + c];
      (c == 0 ? u.x : c == 1 ? u.y : u.z) = 1.0;
    }
    // Every run refines the same topology: the first records how it made the refined points,
    // and the later ones make only those points again, the same way.
    if (batch == 0) {
      if (!split_face(unit_, quad, method_, refined_, child_quad, split_scratch_, &recipe_)) return false;
    } else {
      split_points(unit_, recipe_, method_, refined_.points, split_scratch_);
    }
    int r = 0;
    auto put = [&](const Vec3r& v) {
      if (batch == 0) dense_.resize(static_cast<std::size_t>(r + 1) * n, 0.0);
      for (int c = 0; c < 3 && 3 * batch + c < n; ++c)
        dense_[static_cast<std::size_t>(r) * n + 3 * batch + c] = c == 0 ? v.x : c == 1 ? v.y : v.z;
      ++r;
    };
    for (int k = 0; k < 4; ++k) {
      SplitTemplate::Child& child = built_.children[k];
      // Every batch's refined mesh has the first one's topology: later batches take the same
      // points of it that the first batch's gathering and extraction found.
      if (batch > 0) {
        if (child.kind == SplitChild::kPatch) {
          grid_from_slots(refined_.points, child_slots_[k], grid);
          for (const Vec3r& g : grid) put(g);
        } else {
          for (int source : child_sources_[k]) put(refined_.points[source]);
        }
        continue;
      }
      child.first_row = static_cast<std::uint32_t>(r);
      if (regular_patch_slots(refined_, child_quad[k], mode_, child_slots_[k], ring_) &&
          grid_from_slots(refined_.points, child_slots_[k], grid)) {
        child.kind = SplitChild::kPatch;
        for (const Vec3r& g : grid) put(g);
        continue;
      }
      child.kind = SplitChild::kNeighbourhood;
      child.quad = extract_neighbourhood(refined_, child_quad[k], child_, split_scratch_);
      for (const Vec3r& p : child_.points) put(p);
      // extract_neighbourhood's remap numbers the refined points it copied.
      child_sources_[k].resize(child_.points.size());
      for (std::size_t source = 0; source < split_scratch_.remap.size(); ++source)
        if (const int m = split_scratch_.remap[source]; m >= 0) child_sources_[k][m] = static_cast<int>(source);
      child.quads_begin = static_cast<std::uint32_t>(scratch_.quads.size());
      child.quad_count = static_cast<std::uint32_t>(child_.quads.size());
      child.points_begin = static_cast<std::uint32_t>(scratch_.point_crease.size());
      child.point_count = static_cast<std::uint32_t>(child_.points.size());
      append(scratch_.quads, child_.quads);
      append(scratch_.across, child_.across);
      append(scratch_.boundary, child_.boundary);
      append(scratch_.sharpness, child_.sharpness);
      append(scratch_.point_crease, child_.point_crease);
    }
    rows = r;
  }
  for (int r = 0; r < rows; ++r) {
    scratch_.row_begin.push_back(static_cast<std::uint32_t>(scratch_.column.size()));
    for (int p = 0; p < n; ++p) {
      const double w = dense_[static_cast<std::size_t>(r) * n + p];
      if (w == 0.0) continue;
      scratch_.column.push_back(static_cast<std::uint16_t>(p));
      scratch_.weight.push_back(w);
    }
    scratch_.row_size.push_back(static_cast<std::uint16_t>(scratch_.column.size() - scratch_.row_begin.back()));
  }
  built_.key_begin = 0;
  built_.key_size = static_cast<std::uint32_t>(key_.size());
  append(scratch_.keys, key_);
  return true;
}

}  // namespace fdtess
