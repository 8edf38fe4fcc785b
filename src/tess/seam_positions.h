#pragma once
// The positions a face writes on its UV seams, taken from the faces that own them
// (seam_sources.h), for the tessellator's span buffer (tessellator.cpp).
#include <algorithm>

#include "tess/seam_sources.h"
#include "tess/tessellator.h"

namespace fdtess {

// The positions a face takes across UV seams (seam_sources.h), fetched as the face's rows reach
// them: per borrowed element a segment of at most kSegment steps is kept, so memory does not
// grow with the depth. Normals stay the face's own: where a seam is also a sharp crease, each
// side has its own normal.
class SeamPositions {
 public:
  SeamPositions(int size, TessellationWorker& owners) : n_(size), owners_(owners) {}

  void begin(const FaceBorrows* b) {
    borrows_ = b;
    for (Segment& s : segments_) s.first = s.last = -1;
  }

  // Whether the face begun borrows any position.
  bool active() const { return borrows_ != nullptr; }

  // Replaces p by the borrowed position where (i, j) is a borrowed sample.
  void apply(int i, int j, Vec3r& p) {
    if (!borrows_ || (i != 0 && i != n_ && j != 0 && j != n_)) return;
    int e, t;
    element_of(i, j, e, t);
    if (!(borrows_->elements & (1u << e))) return;
    Segment& s = segments_[e];
    if (t < s.first || t > s.last) fetch(e, t);
    p = s.positions[t - s.first];
  }

 private:
  static constexpr int kSegment = 256;
  struct Segment {
    int first = -1, last = -1;  // steps held, inclusive
    Vec3r positions[kSegment];
  };

  // Steps [t, ...) of element e in the order our rows reach them: edges 2 and 3 are reached
  // from their far end.
  void fetch(int e, int t) {
    Segment& s = segments_[e];
    const bool backwards = e == 6 || e == 7;
    if (e < 4) s.first = s.last = 0;
    else if (backwards) s.first = std::max(1, t - kSegment + 1), s.last = t;
    else s.first = t, s.last = std::min(n_ - 1, t + kSegment - 1);
    const int theirs = borrows_->from[e].element;
    int lo = n_, hi = 0;  // the owner's rows that hold them
    for (int u : {s.first, s.last}) {
      int oi, oj;
      owner_point(theirs, u, oi, oj);
      lo = std::min(lo, oj), hi = std::max(hi, oj);
    }
    Collector c(this, e, theirs);
    owners_.run_rows(c, borrows_->from[e].owner, lo, hi + 1);
  }

  // The owner's lattice point for our step t: the same corner, or the same edge run the other
  // way (the two faces of an edge of an oriented mesh run it in opposite directions).
  void owner_point(int owner_element, int t, int& i, int& j) const {
    if (owner_element < 4) {
      i = (owner_element == 1 || owner_element == 2) ? n_ : 0;
      j = (owner_element >= 2) ? n_ : 0;
      return;
    }
    edge_point(owner_element - 4, n_ - t, n_, i, j);
  }
  // Which border element (i, j) is on (corner k = k, edge k = 4 + k), and its step along it.
  void element_of(int i, int j, int& e, int& t) const {
    t = 0;
    if ((i == 0 || i == n_) && (j == 0 || j == n_)) {
      e = j == 0 ? (i == 0 ? 0 : 1) : (i == n_ ? 2 : 3);
      return;
    }
    if (j == 0) e = 4, t = i;
    else if (i == n_) e = 5, t = j;
    else if (j == n_) e = 6, t = n_ - i;
    else e = 7, t = n_ - j;
  }

  // Picks the segment's samples out of the owner's rows.
  struct Collector : SampleSink {
    Collector(SeamPositions* v, int e, int oe) : values(v), ours(e), theirs(oe) {}
    SeamPositions* values;
    int ours, theirs;
    void samples(const SampleSpan& s) override {
      const int n = values->n_;
      Segment& seg = values->segments_[ours];
      for (int k = 0; k < s.count; ++k) {
        const int i = s.first + k, j = s.row;
        if (i != 0 && i != n && j != 0 && j != n) continue;
        int e, t;
        values->element_of(i, j, e, t);
        if (e != theirs) continue;
        const int step = theirs < 4 ? 0 : n - t;  // our step
        if (step >= seg.first && step <= seg.last) seg.positions[step - seg.first] = s.positions[k];
      }
    }
  };

  int n_;
  TessellationWorker& owners_;
  const FaceBorrows* borrows_ = nullptr;
  Segment segments_[8];
};

}  // namespace fdtess
