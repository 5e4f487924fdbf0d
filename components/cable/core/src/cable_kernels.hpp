// The cable model's per-element loops (private to the cable core): the chain springs, the
// per-mass terms and the RK4 stage arithmetic, on structure-of-arrays state ([x(n), y(n),
// z(n)] of n masses, CableState order).
//
// Each element goes through the operations of the force laws in the order CableModel states
// (cable_model.cpp), one correctly rounded IEEE operation at a time, and no element depends
// on another, so the compiler may run several elements at once. The loops are built twice
// (cable_kernels.cpp): for the baseline x86-64 (or any other) instruction set and, on
// x86-64, with AVX2 (4 doubles at a time). Both give the same bits: vector and scalar
// add/sub/mul/div/sqrt round alike, the build contracts nothing into FMAs
// (-ffp-contract=off) and reassociates nothing (-fno-fast-math). best() picks the AVX2 build
// when the CPU has it.
#pragma once

namespace tandem::cable::kernels {

/// The spring-damper law of every chain spring (tandem::physics::SpringDamperParams).
struct SpringLaw {
  double minus_c_n_s_m = 0.0;  // -c
  double k_n_m = 0.0;
  double rest_length_m = 0.0;  // > 0 (derive() checks it)
  bool tension_only = false;
};

/// The per-mass constants (arrays of n, CableState order) and the uniform wind of one
/// evaluation.
struct MassTerms {
  const double *m_kg, *weight_n, *air_friction_n_s_m, *drag_factor_kg_m, *ground_repulsion_n_m,
      *ground_friction_n_s_m, *ground_absorption_n_s_m;
  double ground_height_m;
  double wind_m_s[3];
};

struct Kernels {
  /// Springs between consecutive points i and i + 1 (i = 0 .. count - 1): f[i] = the force on
  /// point i, (-c) (v_i - v_{i+1}), minus ((k (r - L)) / r) s where the spring part acts
  /// (r > 0; tension-only r >= L), s = p_i - p_{i+1}, r = sqrt((s_x^2 + s_y^2) + s_z^2).
  void (*chain_springs)(const SpringLaw& law, int count, const double* px, const double* py, const double* pz,
                        const double* vx, const double* vy, const double* vz, double* fx, double* fy, double* fz);
  /// On a = the accumulated spring forces, in place: a_z - m g; v_rel = v - s w (s = shelter[i],
  /// or v - w if shelter is null); a - c_air v_rel; a - (drag sqrt((x^2 + y^2) + z^2)) v_rel;
  /// below the ground a_z + k_g depth, a_x - c_gf v_x, a_y - c_gf v_y, moving down a_z - c_ga v_z;
  /// then a / m.
  void (*mass_terms)(const MassTerms& t, int n, const double* shelter, const double* pz, const double* vx,
                     const double* vy, const double* vz, double* ax, double* ay, double* az);
  /// RK4 stage over y = [p; v] (6n numbers): s = y0 + h [v_k; a_k] (3n each).
  void (*stage)(int n3, double h, const double* y0, const double* v_k, const double* a_k, double* s);
  /// RK4 step: out = y0 + h6 (((k1 + 2 k2) + 2 k3) + k4), with k = [v; a] of the four stages
  /// (v1 = the velocities of y0).
  void (*combine)(int n3, double h6, const double* y0, const double* v2, const double* v3, const double* v4,
                  const double* a1, const double* a2, const double* a3, const double* a4, double* out);
};

/// The widest build this CPU runs (chosen once).
const Kernels& best();
/// Each build on its own (for the test that they agree): the baseline one, and the AVX2 one
/// if it was built and this CPU runs it (else null).
const Kernels& baseline_build();
const Kernels* avx2_build();

}  // namespace tandem::cable::kernels
