// Plastic flow of thesis algorithm 2 (O'Brien et al. 2002, as used by Müller et al. 2004):
// the deviatoric part of the elastic strain beyond the yield norm gamma1 flows into the
// plastic strain, which is then bounded by gamma2.
#include "forces/solid_internal.h"

#include <algorithm>

namespace biofab::detail {

void plastic_flow(const Eigen::Matrix3d& elastic_strain, double yield, double maximum, double creep,
                  Eigen::Matrix3d& plastic_strain) {
  const Eigen::Matrix3d deviator =
      elastic_strain - (elastic_strain.trace() / 3.0) * Eigen::Matrix3d::Identity();
  const double norm = deviator.norm();  // Frobenius norm
  if (!(norm > yield) || norm == 0.0) return;
  plastic_strain += (creep * (norm - yield) / norm) * deviator;
  const double plastic_norm = plastic_strain.norm();
  if (plastic_norm > maximum) plastic_strain *= maximum / plastic_norm;
}

}  // namespace biofab::detail
