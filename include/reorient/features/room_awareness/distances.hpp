#pragma once
/// @file
/// Distances between what the camera sees now and the trained background around a view hypothesis
/// (thesis §3.5.2): the histogram norms SSD (eq. 3.21) and χ² (eq. 3.22), the patch search of eq. 3.23
/// with the column wrap-around the printed equation leaves out, and the artificial ideal measurement
/// built from ground truth (eq. 3.24–3.25, §4.2.4 eq. 4.5–4.7) for evaluating the filter.
///
/// Perception is a sparse list of (tile id, histogram) for the tiles seen in this frame. Its tile ids
/// come from projecting the cylinder with the robot's pose estimate, so they are positioned relative to
/// the tile the estimate's optical axis hits, the view centre tile v. A candidate view tile t means "the
/// camera really looks at t": the perceived patch is shifted by t − v and compared with the model there.
/// If the estimate is right the minimum is at t = v; if the estimate sits on a twin, the minimum is where
/// the camera really looks, which is what the view filter tracks.
///
/// Aggregation, exactly: for candidate t, shift (Δrow, Δcol) = (row(t) − row(v), col(t) − col(v)), or
/// (0, col(t) − col(v)) for the column-only kinds ssd and chi2. Every perceived tile k at (row_k, col_k)
/// is paired with model tile (row_k + Δrow, (col_k + Δcol) mod columns). A pair is *matched* when that
/// row exists and the model tile has been seen; it then contributes f(m, h_k). Unmatched tiles are either
/// skipped (UnseenTiles::skip) or contribute `unseen_penalty` each (UnseenTiles::penalty); with
/// UnseenTiles::empty a pair on an untrained tile is matched against the empty histogram. The distance is
/// the mean over the contributing tiles:
///
///     d_t = ( Σ_matched f(m, h_k) + [penalty] · unseen_penalty · #unmatched ) / #contributing
///
/// and `unseen_penalty` when nothing contributes. Eq. 3.23 sums instead; the mean makes d_t a per-tile
/// distance whose scale does not depend on how many tiles a frame happens to see, so one weighting
/// temperature τ fits every frame. The penalty (the default) keeps a shift that overlaps only a few,
/// luckily similar, trained tiles from beating a shift that matches the whole patch slightly worse.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient {

/// What the camera sees in one frame: (tile id, normalised histogram) per tile perceived.
template <class Scalar>
using PerceivedTiles = std::vector<std::pair<int, ColourHistogram<Scalar>>>;

/// The per-tile histogram norm f^h.
enum class HistogramNorm {
  ssd,   ///< eq. 3.21
  chi2,  ///< eq. 3.22
};
template <>
struct EnumNames<HistogramNorm> {
  static constexpr std::array<std::pair<const char*, HistogramNorm>, 2> values{{
    {"ssd", HistogramNorm::ssd},
    {"chi2", HistogramNorm::chi2},
  }};
};


/// How a view hypothesis is scored against the model.
enum class ViewDistanceKind {
  ssd,    ///< f = SSD; the patch keeps its rows and slides along the columns (Fig. 3.16 on every row)
  chi2,   ///< f = χ²; as ssd
  patch,  ///< eq. 3.23: the patch slides along rows and columns; f = `patch_norm`
};
template <>
struct EnumNames<ViewDistanceKind> {
  static constexpr std::array<std::pair<const char*, ViewDistanceKind>, 3> values{{
    {"ssd", ViewDistanceKind::ssd},
    {"chi2", ViewDistanceKind::chi2},
    {"patch", ViewDistanceKind::patch},
  }};
};


/// What an unmatched pair (shifted off the band, or onto a tile the model has not seen) contributes.
enum class UnseenTiles {
  skip,     ///< nothing: the mean is over matched tiles only
  penalty,  ///< `unseen_penalty`, counted like a matched tile
  /// An untrained tile holds the empty histogram, f(0, h), counted like a matched tile: a model that
  /// starts at zero before its first sight is copied (§3.4.3), with eq. 3.23 summing every perceived
  /// tile — the literal reading of the thesis, which does not say what an untrained tile contributes.
  /// A pair shifted off the band is skipped.
  empty,
};
template <>
struct EnumNames<UnseenTiles> {
  static constexpr std::array<std::pair<const char*, UnseenTiles>, 3> values{{
    {"skip", UnseenTiles::skip},
    {"penalty", UnseenTiles::penalty},
    {"empty", UnseenTiles::empty},
  }};
};


template <class Scalar>
struct ViewDistanceParams {
  ViewDistanceKind kind{ViewDistanceKind::ssd};  ///< the thesis' final choice (§4.3)
  HistogramNorm patch_norm{HistogramNorm::ssd};  ///< f for kind = patch
  UnseenTiles unseen{UnseenTiles::penalty};
  /// Units of f. SSD of two normalised histograms lies in [0, 2], χ² in [0, 1]; unrelated room tiles are
  /// typically 0.1–0.3 apart under SSD, so 0.25 scores an unknown tile like a clearly different one.
  Scalar unseen_penalty{0.25};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(unseen_penalty) && unseen_penalty >= Scalar(0),
                   "ViewDistanceParams: unseen_penalty must be finite and >= 0, got ", unseen_penalty);
  }
};

/// f_ssd(m, h) = Σ_b (m_b − h_b)² (thesis eq. 3.21).
template <class Scalar>
Scalar ssd_distance(const ColourHistogram<Scalar>& m, const ColourHistogram<Scalar>& h) {
  return (m - h).squaredNorm();
}

/// f_χ²(m, h) = ½ Σ_b (m_b − h_b)² / (m_b + h_b) (thesis eq. 3.22); bins empty in both are skipped (0/0).
template <class Scalar>
Scalar chi2_distance(const ColourHistogram<Scalar>& m, const ColourHistogram<Scalar>& h) {
  Scalar sum(0);
  for (int b = 0; b < kColourBins; ++b) {
    const Scalar s = m[b] + h[b];
    if (s > Scalar(0)) {
      const Scalar d = m[b] - h[b];
      sum += d * d / s;
    }
  }
  return sum / Scalar(2);
}

template <class Scalar>
Scalar histogram_distance(HistogramNorm norm, const ColourHistogram<Scalar>& m, const ColourHistogram<Scalar>& h) {
  return norm == HistogramNorm::chi2 ? chi2_distance(m, h) : ssd_distance(m, h);
}

/// Throws InvalidArgument unless every perceived tile id is on the cylinder and every histogram is
/// finite and non-negative (χ² is undefined for negative bins).
template <class Scalar>
void check_perceived(const Cylinder<Scalar>& cylinder, const PerceivedTiles<Scalar>& perceived) {
  for (std::size_t k = 0; k < perceived.size(); ++k) {
    const int id = perceived[k].first;
    REORIENT_CHECK(id >= 0 && id < cylinder.tiles(), "perceived tile ", k, ": tile id ", id, " outside [0, ",
                   cylinder.tiles(), ")");
    REORIENT_CHECK(perceived[k].second.allFinite() && perceived[k].second.minCoeff() >= Scalar(0), "perceived tile ", k,
                   " (id ", id, "): histogram must be finite and non-negative");
  }
}

/// Throws InvalidArgument unless the model has one histogram per cylinder tile.
template <class Scalar>
void check_model(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model) {
  REORIENT_CHECK(model.tiles() == cylinder.tiles(), "BackgroundModel has ", model.tiles(),
                 " tile histograms, the cylinder has ", cylinder.tiles(), " tiles (", cylinder.rows(), " x ",
                 cylinder.columns(), ")");
}

namespace detail {

template <class Scalar>
Scalar shifted_patch_distance(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                              const PerceivedTiles<Scalar>& perceived, HistogramNorm norm, int drow, int dcol,
                              const ViewDistanceParams<Scalar>& params) {
  Scalar sum(0);
  int contributing = 0, unmatched = 0;
  for (const auto& [id, h] : perceived) {
    const int row = cylinder.row_of(id) + drow;
    if (row < 0 || row >= cylinder.rows()) {
      ++unmatched;
      continue;
    }
    // Cylinder::tile wraps the column: the modulo eq. 3.23 omits (§3.5.2).
    const int t = cylinder.tile(row, cylinder.column_of(id) + dcol);
    if (!model.seen(t)) {
      if (params.unseen == UnseenTiles::empty) {
        sum += histogram_distance(norm, ColourHistogram<Scalar>::Zero().eval(), h);
        ++contributing;
      } else {
        ++unmatched;
      }
      continue;
    }
    sum += histogram_distance(norm, model.mean(t), h);
    ++contributing;
  }
  if (params.unseen == UnseenTiles::penalty) {
    sum += Scalar(unmatched) * params.unseen_penalty;
    contributing += unmatched;
  }
  return contributing > 0 ? sum / Scalar(contributing) : params.unseen_penalty;
}

inline HistogramNorm norm_of(ViewDistanceKind kind, HistogramNorm patch_norm) {
  switch (kind) {
    case ViewDistanceKind::chi2:
      return HistogramNorm::chi2;
    case ViewDistanceKind::patch:
      return patch_norm;
    case ViewDistanceKind::ssd:
      break;
  }
  return HistogramNorm::ssd;
}

}  // namespace detail

/// d_t for one candidate view tile t (see the file comment for the aggregation).
template <class Scalar>
Scalar view_distance_at(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                        const PerceivedTiles<Scalar>& perceived, int view_center_tile, int candidate_tile,
                        const ViewDistanceParams<Scalar>& params = {}) {
  params.validate();
  check_model(cylinder, model);
  check_perceived(cylinder, perceived);
  REORIENT_CHECK(view_center_tile >= 0 && view_center_tile < cylinder.tiles(), "view_distance_at: view_center_tile ",
                 view_center_tile, " outside [0, ", cylinder.tiles(), ")");
  REORIENT_CHECK(candidate_tile >= 0 && candidate_tile < cylinder.tiles(), "view_distance_at: candidate_tile ",
                 candidate_tile, " outside [0, ", cylinder.tiles(), ")");
  const bool rows_shift = params.kind == ViewDistanceKind::patch;
  const int drow = rows_shift ? cylinder.row_of(candidate_tile) - cylinder.row_of(view_center_tile) : 0;
  const int dcol = cylinder.column_of(candidate_tile) - cylinder.column_of(view_center_tile);
  return detail::shifted_patch_distance(cylinder, model, perceived, detail::norm_of(params.kind, params.patch_norm),
                                        drow, dcol, params);
}

/// The distance table d_t for every tile t, written into `out` (resized to cylinder.tiles(); no
/// allocation once it has that size). Cost: tiles × perceived histogram distances for kind = patch,
/// columns × perceived for the column-only kinds (both rows of a column share the value).
template <class Scalar>
void view_distances(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                    const PerceivedTiles<Scalar>& perceived, int view_center_tile,
                    const ViewDistanceParams<Scalar>& params, std::vector<Scalar>& out) {
  params.validate();
  check_model(cylinder, model);
  check_perceived(cylinder, perceived);
  REORIENT_CHECK(view_center_tile >= 0 && view_center_tile < cylinder.tiles(), "view_distances: view_center_tile ",
                 view_center_tile, " outside [0, ", cylinder.tiles(), ")");
  out.resize(static_cast<std::size_t>(cylinder.tiles()));
  const HistogramNorm norm = detail::norm_of(params.kind, params.patch_norm);
  const int vrow = cylinder.row_of(view_center_tile), vcol = cylinder.column_of(view_center_tile);
  if (params.kind == ViewDistanceKind::patch) {
    for (int t = 0; t < cylinder.tiles(); ++t)
      out[static_cast<std::size_t>(t)] = detail::shifted_patch_distance(
          cylinder, model, perceived, norm, cylinder.row_of(t) - vrow, cylinder.column_of(t) - vcol, params);
    return;
  }
  for (int c = 0; c < cylinder.columns(); ++c) {
    const Scalar d = detail::shifted_patch_distance(cylinder, model, perceived, norm, 0, c - vcol, params);
    for (int r = 0; r < cylinder.rows(); ++r) out[static_cast<std::size_t>(cylinder.tile(r, c))] = d;
  }
}

/// Distance along the wall between two wall points: the arc between their polar angles times the
/// radius, combined with the height difference (thesis eq. 3.25 = eq. 4.6).
template <class Scalar>
Scalar wall_distance(const Cylinder<Scalar>& cylinder, const WallPoint<Scalar>& a, const WallPoint<Scalar>& b) {
  using std::sqrt;
  const Scalar arc = angle_diff(a.theta, b.theta) * cylinder.radius();
  const Scalar dz = a.z - b.z;
  return sqrt(arc * arc + dz * dz);
}

/// The artificial ideal measurement (thesis eq. 3.24 and eq. 4.5–4.7): for every tile, one minus the
/// normal density (μ = 0, σ) at the tile centre's wall distance from the true view point, normalised by
/// the sum over all tiles. Minimal at the tile the camera really looks at; needs ground truth, so it is
/// for evaluating the filter, as in §4.2.5. Values differ by about pdf(0)/tiles between the best and the
/// worst tile, so a filter weighting them needs a small temperature (≈ 0.002 for 52 tiles, σ = 1 m).
///
/// σ in metres along the wall; the thesis uses one tile width (2πr / columns ≈ 1 m for r = 4 m and 26
/// columns). σ must be at least 1/√(2π) ≈ 0.399 m: below that the density at 0 exceeds 1 and eq. 3.24
/// turns negative near the true view point.
template <class Scalar>
void ideal_distances(const Cylinder<Scalar>& cylinder, const WallPoint<Scalar>& true_view, Scalar sigma,
                     std::vector<Scalar>& out) {
  using std::exp;
  using std::isfinite;
  using std::sqrt;
  const Scalar min_sigma = Scalar(1) / sqrt(Scalar(2) * pi_v<Scalar>);
  REORIENT_CHECK(isfinite(sigma) && sigma >= min_sigma, "ideal_distances: sigma must be >= 1/sqrt(2 pi) = ", min_sigma,
                 " m, got ", sigma);
  REORIENT_CHECK(isfinite(true_view.theta) && isfinite(true_view.z), "ideal_distances: true view point must be finite");
  out.resize(static_cast<std::size_t>(cylinder.tiles()));
  const Scalar norm = Scalar(1) / (sigma * sqrt(Scalar(2) * pi_v<Scalar>));
  Scalar total(0);
  for (int t = 0; t < cylinder.tiles(); ++t) {
    const WallPoint<Scalar> center{
        cylinder.column_angle(cylinder.column_of(t)),
        cylinder.params().z_min + (Scalar(cylinder.row_of(t)) + Scalar(0.5)) * cylinder.row_height()};
    const Scalar d = wall_distance(cylinder, true_view, center);
    const Scalar v = Scalar(1) - norm * exp(-d * d / (Scalar(2) * sigma * sigma));
    out[static_cast<std::size_t>(t)] = v;
    total += v;
  }
  // total > 0: every term is >= 0 and at most one tile centre can be at distance 0 from the view point.
  for (auto& v : out) v /= total;
}

}  // namespace reorient
