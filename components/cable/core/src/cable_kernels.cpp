// The cable model's per-element loops (cable_kernels.hpp), built once per instruction set:
// plain (namespace baseline, with best()) and, with TANDEM_CABLE_KERNELS_AVX2 and -mavx2,
// as namespace avx2. Only plain doubles and builtins here (no Eigen, no inline functions of
// a header), so the two builds share no symbol the linker could mix up.
#include "cable_kernels.hpp"

namespace tandem::cable::kernels {

#ifdef TANDEM_CABLE_KERNELS_AVX2
namespace avx2 {
#else
namespace baseline {
#endif

namespace {

template <bool kTensionOnly>
void chain_springs_t(const SpringLaw& law, int count, const double* __restrict px, const double* __restrict py,
                     const double* __restrict pz, const double* __restrict vx, const double* __restrict vy,
                     const double* __restrict vz, double* __restrict fx, double* __restrict fy, double* __restrict fz) {
  const double minus_c = law.minus_c_n_s_m;
  const double k = law.k_n_m;
  const double rest_m = law.rest_length_m;
  for (int i = 0; i < count; ++i) {
    const double sx = px[i] - px[i + 1];
    const double sy = py[i] - py[i + 1];
    const double sz = pz[i] - pz[i + 1];
    const double r = __builtin_sqrt(sx * sx + sy * sy + sz * sz);
    const double f_x = minus_c * (vx[i] - vx[i + 1]);
    const double f_y = minus_c * (vy[i] - vy[i + 1]);
    const double f_z = minus_c * (vz[i] - vz[i + 1]);
    const double kr = k * (r - rest_m) / r;
    // spring_damper_force_on_a's "r > 0 && !(tension_only && r < L)", as one comparison of
    // doubles (with L > 0, r >= L implies r > 0; a NaN r fails both forms).
    const bool acts = kTensionOnly ? r >= rest_m : r > 0.0;
    fx[i] = acts ? f_x - kr * sx : f_x;
    fy[i] = acts ? f_y - kr * sy : f_y;
    fz[i] = acts ? f_z - kr * sz : f_z;
  }
}

void chain_springs(const SpringLaw& law, int count, const double* px, const double* py, const double* pz,
                   const double* vx, const double* vy, const double* vz, double* fx, double* fy, double* fz) {
  if (law.tension_only) {
    chain_springs_t<true>(law, count, px, py, pz, vx, vy, vz, fx, fy, fz);
  } else {
    chain_springs_t<false>(law, count, px, py, pz, vx, vy, vz, fx, fy, fz);
  }
}

template <bool kSheltered>
void mass_terms_t(const MassTerms& t, int n, const double* __restrict shelter, const double* __restrict pz,
                  const double* __restrict vx, const double* __restrict vy, const double* __restrict vz,
                  double* __restrict ax, double* __restrict ay, double* __restrict az) {
  const double* __restrict m_kg = t.m_kg;
  const double* __restrict weight = t.weight_n;
  const double* __restrict c_air = t.air_friction_n_s_m;
  const double* __restrict drag = t.drag_factor_kg_m;
  const double* __restrict k_g = t.ground_repulsion_n_m;
  const double* __restrict c_gf = t.ground_friction_n_s_m;
  const double* __restrict c_ga = t.ground_absorption_n_s_m;
  const double ground_m = t.ground_height_m;
  const double wx = t.wind_m_s[0], wy = t.wind_m_s[1], wz = t.wind_m_s[2];
  for (int i = 0; i < n; ++i) {
    double f_x = ax[i];
    double f_y = ay[i];
    double f_z = az[i] - weight[i];
    // Air friction and drag on the air-relative velocity (eq. 21, wind at this mass).
    const double rx = kSheltered ? vx[i] - shelter[i] * wx : vx[i] - wx;
    const double ry = kSheltered ? vy[i] - shelter[i] * wy : vy[i] - wy;
    const double rz = kSheltered ? vz[i] - shelter[i] * wz : vz[i] - wz;
    f_x = f_x - c_air[i] * rx;
    f_y = f_y - c_air[i] * ry;
    f_z = f_z - c_air[i] * rz;
    const double drag_n_s_m = drag[i] * __builtin_sqrt(rx * rx + ry * ry + rz * rz);
    f_x = f_x - drag_n_s_m * rx;
    f_y = f_y - drag_n_s_m * ry;
    f_z = f_z - drag_n_s_m * rz;
    // Ground: repulsion up, friction on the horizontal velocity, absorption while moving down.
    // Every operand is loaded whether or not it is used, so the branches become selects.
    const double depth_m = ground_m - pz[i];
    const double k_ground = k_g[i], c_friction = c_gf[i], c_absorb = c_ga[i], v_z = vz[i];
    f_z = depth_m > 0.0 ? f_z + k_ground * depth_m : f_z;
    f_x = depth_m > 0.0 ? f_x - c_friction * vx[i] : f_x;
    f_y = depth_m > 0.0 ? f_y - c_friction * vy[i] : f_y;
    const double absorbed_z = v_z < 0.0 ? f_z - c_absorb * v_z : f_z;
    f_z = depth_m > 0.0 ? absorbed_z : f_z;
    ax[i] = f_x / m_kg[i];
    ay[i] = f_y / m_kg[i];
    az[i] = f_z / m_kg[i];
  }
}

void mass_terms(const MassTerms& t, int n, const double* shelter, const double* pz, const double* vx,
                const double* vy, const double* vz, double* ax, double* ay, double* az) {
  if (shelter) {
    mass_terms_t<true>(t, n, shelter, pz, vx, vy, vz, ax, ay, az);
  } else {
    mass_terms_t<false>(t, n, shelter, pz, vx, vy, vz, ax, ay, az);
  }
}

void stage(int n3, double h, const double* __restrict y0, const double* __restrict v_k,
           const double* __restrict a_k, double* __restrict s) {
  for (int i = 0; i < n3; ++i) s[i] = y0[i] + h * v_k[i];
  for (int i = 0; i < n3; ++i) s[n3 + i] = y0[n3 + i] + h * a_k[i];
}

void combine(int n3, double h6, const double* __restrict y0, const double* __restrict v2,
             const double* __restrict v3, const double* __restrict v4, const double* __restrict a1,
             const double* __restrict a2, const double* __restrict a3, const double* __restrict a4,
             double* __restrict out) {
  const double* __restrict v1 = y0 + n3;
  for (int i = 0; i < n3; ++i) out[i] = y0[i] + h6 * (v1[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
  for (int i = 0; i < n3; ++i) out[n3 + i] = y0[n3 + i] + h6 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
}

}  // namespace

extern const Kernels table;
const Kernels table = {chain_springs, mass_terms, stage, combine};

}  // namespace avx2 or baseline

#ifndef TANDEM_CABLE_KERNELS_AVX2
#ifdef TANDEM_CABLE_HAVE_AVX2
namespace avx2 {
extern const Kernels table;
}
#endif

const Kernels& baseline_build() { return baseline::table; }

const Kernels* avx2_build() {
#ifdef TANDEM_CABLE_HAVE_AVX2
  static const Kernels* runs = __builtin_cpu_supports("avx2") ? &avx2::table : nullptr;
  return runs;
#else
  return nullptr;
#endif
}

const Kernels& best() {
  static const Kernels& chosen = avx2_build() ? *avx2_build() : baseline_build();
  return chosen;
}
#endif

}  // namespace tandem::cable::kernels
