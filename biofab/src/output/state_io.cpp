// The run's records in a checkpoint (state_io.h): each structure's fields listed once, in a
// visit that writes them or reads them back.
#include "output/state_io.h"

namespace biofab::detail {

namespace {

struct Put {
  StateWriter& out;
  template <typename T>
  void operator()(T& value) {
    out.put(value);
  }
};
struct Get {
  StateReader& in;
  template <typename T>
  void operator()(T& value) {
    in.get(value);
  }
};

// A new field in one of these structures changes its size: add it to its list below.
static_assert(sizeof(DoubletMorphology) == 2 * sizeof(std::uint32_t) + 5 * sizeof(double));
static_assert(sizeof(FrameIndicators) == 9 * sizeof(double) + sizeof(std::size_t));
static_assert(sizeof(RunIndicators) == 8 * sizeof(double) + sizeof(std::size_t));

template <typename Visit>
void fields(Visit& visit, DoubletMorphology& m) {
  visit(m.first), visit(m.second), visit(m.length), visit(m.width), visit(m.contact_length), visit(m.lobe_radius),
      visit(m.sin2theta);
}
template <typename Visit>
void fields(Visit& visit, FrameIndicators& f) {
  visit(f.potential_energy), visit(f.total_energy), visit(f.energy_change_per_step), visit(f.volume_drift),
      visit(f.density_drift), visit(f.momentum_drift), visit(f.neighbour_change), visit(f.dt), visit(f.stable_dt),
      visit(f.dt_over_stable);
}
template <typename Visit>
void fields(Visit& visit, RunIndicators& r) {
  visit(r.largest_volume_drift), visit(r.largest_density_drift), visit(r.final_drift), visit(r.largest_momentum_drift),
      visit(r.momentum_scale), visit(r.largest_energy_increase_per_step), visit(r.largest_neighbour_change),
      visit(r.largest_dt_over_stable), visit(r.smallest_stable_dt);
}
template <typename Visit>
void fields(Visit& visit, SurfaceMeasures& s) {
  visit(s.area), visit(s.volume), visit(s.has_drift), visit(s.volume_difference), visit(s.distance_voxels),
      visit(s.inside_share), visit(s.has_doublet);
  fields(visit, s.doublet);
  visit(s.silhouette);
}
template <typename Visit>
void fields(Visit& visit, SurfaceSummary& s) {
  visit(s.enabled), visit(s.mode), visit(s.voxel_size), visit(s.every), visit(s.frames), visit(s.first_volume),
      visit(s.largest_volume_change), visit(s.final_volume_change), visit(s.has_drift),
      visit(s.largest_volume_difference), visit(s.largest_distance_voxels), visit(s.smallest_inside_share);
}

// An optional structure: a flag, then its fields.
template <typename T>
void put_optional(Put& visit, std::optional<T>& value) {
  bool present = value.has_value();
  visit(present);
  if (present) fields(visit, *value);
}
template <typename T>
void get_optional(Get& visit, std::optional<T>& value) {
  bool present = false;
  visit(present);
  value.reset();
  if (present) fields(visit, value.emplace());
}

template <typename Visit>
void row_fields(Visit& visit, MetricsRow& row) {
  visit(row.frame), visit(row.time), visit(row.mean_density), visit(row.kinetic_energy), visit(row.total_volume),
      visit(row.momentum), visit(row.fluid);
}

// A structure whose fields() list is all there is to it, written or read.
template <typename T>
void put_fields(StateWriter& out, const T& value) {
  Put visit{out};
  fields(visit, const_cast<T&>(value));  // the visit only reads
}
template <typename T>
void get_fields(StateReader& in, T& value) {
  Get visit{in};
  fields(visit, value);
}

}  // namespace

void put_record(StateWriter& out, const MetricsRow& row) {
  Put visit{out};
  MetricsRow& r = const_cast<MetricsRow&>(row);  // the visit only reads
  row_fields(visit, r);
  out.put(static_cast<std::uint64_t>(r.pairs.size()));
  for (DoubletMorphology& pair : r.pairs) fields(visit, pair);
  put_optional(visit, r.indicators);
  put_optional(visit, r.surface);
}

void get_record(StateReader& in, MetricsRow& row) {
  Get visit{in};
  row = MetricsRow{};
  row_fields(visit, row);
  row.pairs.resize(in.count(sizeof(DoubletMorphology)));
  for (DoubletMorphology& pair : row.pairs) fields(visit, pair);
  get_optional(visit, row.indicators);
  get_optional(visit, row.surface);
}

void put_record(StateWriter& out, const RunIndicators& summary) { put_fields(out, summary); }
void get_record(StateReader& in, RunIndicators& summary) { get_fields(in, summary); }
void put_record(StateWriter& out, const SurfaceSummary& summary) { put_fields(out, summary); }
void get_record(StateReader& in, SurfaceSummary& summary) { get_fields(in, summary); }

}  // namespace biofab::detail
