// Global-nearest-neighbour association (Stone Soup "data associator" role): the gated
// track/plot pairs are split into independent clusters (tracks linked through shared plots);
// each cluster is solved optimally with the Hungarian algorithm. Cost stays near-linear in the
// number of gated pairs when intruders are apart, cubic only inside a cluster.
#pragma once

#include <cstddef>
#include <vector>

namespace dsaa::tracking {

/// Optimal assignment for a rows x cols cost matrix (row-major). Entries >= forbidden are never
/// chosen. Returns for each row its column, or -1. Minimises the total cost among the
/// assignments with the largest number of pairs.
std::vector<int> solve_assignment(const std::vector<double>& cost, std::size_t rows, std::size_t cols,
                                  double forbidden);

struct GatedPair {
  int track = 0;   // index into the caller's track list
  int plot = 0;    // index into the caller's plot list
  double cost = 0; // e.g. d2 + ln det S
};

/// GNN over sparse gated pairs. Returns for each track index (0..n_tracks-1) its plot or -1.
std::vector<int> associate_gnn(const std::vector<GatedPair>& pairs, int n_tracks, int n_plots);

}  // namespace dsaa::tracking
