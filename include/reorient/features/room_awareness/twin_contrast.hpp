#pragma once
/// @file
/// Twin contrast: how differently the n twins would explain this frame's perception, straight from the
/// background model — a check that the room itself tells the twins apart where the camera looks.
///
/// The view filter (§3.5) finds the view direction that best matches the model, and the view
/// confidences (§3.6.1) say which twin's expected view that direction is near. In a hall that looks the
/// same from the twins (two equal ends) the model matches equally at every twin's view, the particles
/// stay wherever the estimate put them, and the confidences confirm the estimate whatever it is: a purge
/// of the wrong twin, or a flip by chance. The contrast detects that case directly.
///
/// The perceived tiles are labelled by the estimate's projection. Because the cylinder is centred on
/// the symmetry centre with a multiple of n columns, the same image region seen from the twin g_m of the
/// estimate is the tile rotated by m columns-per-twin (Cylinder::rotate_tile). So the distance of the
/// perception to the model under twin m is
///
///     D_m = mean over perceived (t, h) of f_ssd(h, model(rotate_tile(t, m)))      (eq. 3.21 per tile)
///
/// where a rotated model tile that has not been seen costs the view distance's unseen penalty (as in
/// the view filter, ViewDistanceParams::unseen; with UnseenTiles::skip it is left out), and the
/// contrast of the frame is
///
///     κ = (D_(2) − D_(1)) / (D_(2) + D_(1) + τ)   ∈ [0, 1),
///
/// with D_(1) ≤ D_(2) the two smallest D_m and τ a distance floor: 0 when the best two twins explain the
/// frame equally well, near 1 when one twin explains it far better. τ keeps two excellent matches apart
/// by noise (D ≈ 0.002 against 0.008 in SSD units: the same tile twice) from reading as contrast; a tile
/// of another part of the hall is typically 0.1–1 away. κ is 0 (no contrast) when fewer than `min_matched` tiles
/// count under the best two twins, or n = 1. So a robot that trained one side of the hall and now sees
/// that side where its estimate expects the untrained one gets a high contrast — the assumption, as in the
/// view filter, that unseen parts of the hall do not look like the seen ones.
///
/// With a bound c on a tile's term (TileOutlierParams), D_m = mean of min(f_ssd, c): a truncated mean, the
/// robust estimate's answer to a view some of whose tiles show something the model never held.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"

namespace reorient {

/// D_m for m = 0 … n−1 into `out` (resized to n; +∞ where fewer than `min_matched` tiles matched).
/// Each tile's term counts at most `max_tile_distance` (a truncated mean, file comment); +∞ keeps every
/// term as it is.
template <class Scalar>
void twin_distances(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                    const PerceivedTiles<Scalar>& perceived, int n, const ViewDistanceParams<Scalar>& distance,
                    int min_matched, std::vector<Scalar>& out,
                    Scalar max_tile_distance = std::numeric_limits<Scalar>::infinity()) {
  out.assign(static_cast<std::size_t>(n), std::numeric_limits<Scalar>::infinity());
  for (int m = 0; m < n; ++m) {
    Scalar sum(0);
    int matched = 0;
    for (const auto& [tile, h] : perceived) {
      const int t = cylinder.rotate_tile(tile, m, n);
      Scalar d;
      if (model.seen(t)) {
        d = ssd_distance(model.mean(t), h);
      } else if (distance.unseen == UnseenTiles::penalty) {
        d = distance.unseen_penalty;
      } else if (distance.unseen == UnseenTiles::empty) {
        d = h.squaredNorm();  // f_ssd(0, h)
      } else {
        continue;
      }
      sum += std::min(d, max_tile_distance);
      ++matched;
    }
    if (matched >= std::max(1, min_matched)) out[static_cast<std::size_t>(m)] = sum / Scalar(matched);
  }
}

/// κ of the distances with floor τ = `floor` ≥ 0 (file comment); 0 for n < 2 or when a needed D_m is +∞.
template <class Scalar>
Scalar twin_contrast(const std::vector<Scalar>& distances, Scalar floor) {
  if (distances.size() < 2) return Scalar(0);
  Scalar best = std::numeric_limits<Scalar>::infinity(), second = best;
  for (const Scalar d : distances) {
    if (d < best) {
      second = best;
      best = d;
    } else if (d < second) {
      second = d;
    }
  }
  if (!(second < std::numeric_limits<Scalar>::infinity())) return Scalar(0);
  const Scalar sum = best + second + floor;
  return sum > Scalar(0) ? (second - best) / sum : Scalar(0);
}

}  // namespace reorient
