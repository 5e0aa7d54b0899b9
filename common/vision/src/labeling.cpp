#include "dsaa/vision/labeling.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "run_labeler.hpp"

namespace dsaa::vision {

namespace detail {

RunLabeler& RunLabeler::local() {
  thread_local RunLabeler l;
  return l;
}

void RunLabeler::begin() {
  runs_.clear();
  parent_.clear();
  prev_begin_ = prev_end_ = 0;
}

int RunLabeler::find_root(int i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];
    i = parent_[i];
  }
  return i;
}

// Runs of object pixels per row (zero bytes skipped eight at a time), union-find between runs of
// consecutive rows that touch 8-connectedly (column ranges overlapping after widening by one).
void RunLabeler::add_row(int r, const uchar* m, int cols) {
  const size_t row_begin = runs_.size();
  for (int c = 0; c < cols;) {
    while (c + 8 <= cols) {
      uint64_t word;
      std::memcpy(&word, m + c, 8);
      if (word) break;
      c += 8;
    }
    while (c < cols && !m[c]) ++c;
    if (c >= cols) break;
    const int c0 = c;
    while (c < cols && m[c]) ++c;
    runs_.push_back({r, c0, c - 1});
    parent_.push_back(static_cast<int>(runs_.size() - 1));
  }
  // Union with the previous row's runs (both lists are sorted by column). A previous row that
  // is not r - 1 shares no pixels with this one.
  if (prev_end_ > prev_begin_ && runs_[prev_begin_].row != r - 1) prev_begin_ = prev_end_;
  size_t p = prev_begin_;
  for (size_t i = row_begin; i < runs_.size(); ++i) {
    const Run& cur = runs_[i];
    while (p < prev_end_ && runs_[p].c1 < cur.c0 - 1) ++p;
    for (size_t q = p; q < prev_end_ && runs_[q].c0 <= cur.c1 + 1; ++q) {
      const int a = find_root(static_cast<int>(i)), b = find_root(static_cast<int>(q));
      if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }
  }
  prev_begin_ = row_begin;
  prev_end_ = runs_.size();
}

std::vector<Blob> RunLabeler::blobs(const cv::Mat1f& response, int min_pixels, cv::Mat1i* labels, int rows,
                                    int cols) {
  slot_.assign(runs_.size(), -1);
  acc_.clear();
  const bool weighted = !response.empty();
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int root = find_root(static_cast<int>(i));
    const Run& run = runs_[i];
    if (slot_[root] < 0) {
      slot_[root] = static_cast<int>(acc_.size());
      acc_.push_back({0, run.c0, run.row, run.c1, run.row});
    }
    Acc& a = acc_[slot_[root]];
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
  std::vector<int> order;  // acc_ index of each blob of out
  for (std::size_t k = 0; k < acc_.size(); ++k) {
    const Acc& a = acc_[k];
    if (a.pixels < min_pixels) continue;
    order.push_back(static_cast<int>(k));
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
  if (!labels) {
    std::sort(out.begin(), out.end(), [](const Blob& a, const Blob& b) {
      return a.pixels != b.pixels ? a.pixels > b.pixels : a.weight > b.weight;
    });
    return out;
  }
  // The same order, and the map of each kept blob's runs to its 1-based index in it.
  std::vector<int> idx(out.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return out[a].pixels != out[b].pixels ? out[a].pixels > out[b].pixels : out[a].weight > out[b].weight;
  });
  std::vector<int> label_of_acc(acc_.size(), 0);
  std::vector<Blob> sorted(out.size());
  for (std::size_t i = 0; i < idx.size(); ++i) {
    sorted[i] = out[idx[i]];
    label_of_acc[order[idx[i]]] = static_cast<int>(i) + 1;
  }
  labels->create(rows, cols);
  labels->setTo(0);
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const int l = label_of_acc[slot_[find_root(static_cast<int>(i))]];
    if (l == 0) continue;
    int* row = (*labels)[runs_[i].row];
    for (int c = runs_[i].c0; c <= runs_[i].c1; ++c) row[c] = l;
  }
  return sorted;
}

}  // namespace detail

std::vector<Blob> label_blobs(const cv::Mat1b& mask, const cv::Mat1f& response, int min_pixels, cv::Mat1i* labels) {
  detail::RunLabeler& l = detail::RunLabeler::local();
  l.begin();
  for (int r = 0; r < mask.rows; ++r) l.add_row(r, mask[r], mask.cols);
  return l.blobs(response, min_pixels, labels, mask.rows, mask.cols);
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
