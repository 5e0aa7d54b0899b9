#include "dsaa/vision/labeling.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

namespace {

struct Run {
  int row, c0, c1;  // inclusive columns
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

// Run-based two-pass labeling: runs of object pixels per row, union-find between runs of
// consecutive rows that touch 8-connectedly (column ranges overlapping after widening by one).
// Cost is one scan of the mask plus work proportional to the object pixels.
std::vector<Blob> label_blobs(const cv::Mat1b& mask, const cv::Mat1f& response, int min_pixels) {
  std::vector<Run> runs;
  std::vector<int> parent;
  size_t prev_begin = 0, prev_end = 0;
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask[r];
    const size_t row_begin = runs.size();
    for (int c = 0; c < mask.cols;) {
      if (!m[c]) {
        ++c;
        continue;
      }
      const int c0 = c;
      while (c < mask.cols && m[c]) ++c;
      runs.push_back({r, c0, c - 1});
      parent.push_back(static_cast<int>(runs.size() - 1));
    }
    // Union with the previous row's runs (both lists are sorted by column).
    size_t p = prev_begin;
    for (size_t i = row_begin; i < runs.size(); ++i) {
      const Run& cur = runs[i];
      while (p < prev_end && runs[p].c1 < cur.c0 - 1) ++p;
      for (size_t q = p; q < prev_end && runs[q].c0 <= cur.c1 + 1; ++q) {
        const int a = find_root(parent, static_cast<int>(i)), b = find_root(parent, static_cast<int>(q));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
    prev_begin = row_begin;
    prev_end = runs.size();
  }
  struct Acc {
    int pixels = 0, x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    double sw = 0, su = 0, sv = 0, pu = 0, pv = 0;
  };
  std::vector<int> slot(runs.size(), -1);
  std::vector<Acc> acc;
  const bool weighted = !response.empty();
  for (size_t i = 0; i < runs.size(); ++i) {
    const int root = find_root(parent, static_cast<int>(i));
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(acc.size());
      acc.push_back({0, runs[i].c0, runs[i].row, runs[i].c1, runs[i].row});
    }
    Acc& a = acc[slot[root]];
    const Run& run = runs[i];
    const int n = run.c1 - run.c0 + 1;
    a.pixels += n;
    a.x0 = std::min(a.x0, run.c0);
    a.x1 = std::max(a.x1, run.c1);
    a.y0 = std::min(a.y0, run.row);
    a.y1 = std::max(a.y1, run.row);
    a.pu += 0.5 * (run.c0 + run.c1) * n;
    a.pv += double(run.row) * n;
    if (weighted) {
      const float* q = response[run.row];
      for (int c = run.c0; c <= run.c1; ++c) {
        a.sw += q[c];
        a.su += double(q[c]) * c;
        a.sv += double(q[c]) * run.row;
      }
    }
  }
  std::vector<Blob> out;
  for (const Acc& a : acc) {
    if (a.pixels < min_pixels) continue;
    Blob b;
    b.pixels = a.pixels;
    b.bbox = {a.x0, a.y0, a.x1 - a.x0 + 1, a.y1 - a.y0 + 1};
    if (weighted && a.sw > 0) {
      b.weight = a.sw;
      b.centroid = {a.su / a.sw, a.sv / a.sw};
    } else {
      b.weight = a.pixels;
      b.centroid = {a.pu / a.pixels, a.pv / a.pixels};
    }
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(), [](const Blob& a, const Blob& b) {
    return a.pixels != b.pixels ? a.pixels > b.pixels : a.weight > b.weight;
  });
  return out;
}

int box_gap(const cv::Rect& a, const cv::Rect& b) {
  const int gx = std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
  const int gy = std::max({0, b.y - (a.y + a.height), a.y - (b.y + b.height)});
  return std::max(gx, gy);
}

void merge_into(Blob& a, const Blob& b) {
  const double w = a.weight + b.weight;
  if (w > 0) a.centroid = (a.centroid * a.weight + b.centroid * b.weight) / w;
  a.weight = w;
  a.pixels += b.pixels;
  a.bbox |= b.bbox;
}

Blob gather_largest(const std::vector<Blob>& blobs, int gap_px, std::vector<Blob>& others) {
  Blob c = blobs.front();
  others.assign(blobs.begin() + 1, blobs.end());
  bool changed = true;
  while (changed) {  // each pass removes at least one blob, so at most blobs.size() passes
    changed = false;
    for (auto it = others.begin(); it != others.end();) {
      if (box_gap(c.bbox, it->bbox) <= gap_px) {
        merge_into(c, *it);
        it = others.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
  }
  return c;
}

}  // namespace dsaa::vision
