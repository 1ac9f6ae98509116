# Impedance-controller coefficients of the AMPRO II controllers, transcribed from the
# dissertation (N. Anil Kumar, Texas A&M University) via /work/shared/thesis/tables.yaml.
# The package reads this file (gaitstats.impedance.published); it never reads /work/shared.
# Gait phase t runs 0..1.  Polynomials: value(t) = sum_i c_i * t**i, c_0 first.
# Angles in rad unless the key says _deg; dorsiflexion and knee flexion positive.

stance_end: 0.63                 # eq. 3.2-3.3: polynomials for t < 0.63, then k_0 / d_0 (swing)

level_sets:                      # section 3.2, ankle only (L-shape simulator, subject 70 kg)
  sections:                      # table 3.1: gait-fraction bounds of each reference-angle section
    A: [[0.00, 0.13], [0.13, 0.40], [0.40, 0.63], [0.63, 1.00]]
    B: [[0.00, 0.40], [0.40, 0.63], [0.63, 1.00]]
    C: [[0.00, 0.63], [0.63, 1.00]]          # table prints 0-60 % then 63-100 %; 0.63 used
    D: [[0.00, 1.00]]
  theta_ref_optimized_rad:       # table 3.2
    A: [0.0294, -0.3428, -0.3491, 0.3029]
    B: [-0.4258, -0.4363, 0.0000]
    C: [-0.4363, 0.1453]
    D: [-0.4655]
  theta_ref_tuned_rad:           # table 3.3
    A: [0.0100, -0.0875, -0.3490, 0.0873]
    B: [-0.1745, -0.2617, 0.0000]
    C: [-0.2617, 0.1452]
    D: [-0.2617]
  stiffness_coeffs_Nm_per_rad:   # table A.1, k_0..k_4
    A: [2.21, 586.04, -7061.82, 28322.46, -29870.57]
    B: [0.32, 199.97, -3424.51, 17340.71, -19977.92]
    C: [0.75, 181.16, -3333.05, 17146.19, -19822.71]
    D: [0.00, 136.56, -2596.67, 14144.17, -16520.32]
  damping_coeffs_Nms_per_rad:    # table A.1, d_0..d_4
    A: [0.12, 18.76, -76.20, 88.08, -22.45]
    B: [0.12, 31.21, -158.46, 261.35, -140.21]
    C: [0.18, 35.04, -181.22, 303.05, -164.32]
    D: [0.26, 34.53, -182.97, 311.36, -171.23]
  tuning:                        # section 3.2.2.3, eq. 3.9-3.10: K_tuned = alpha K + gamma, D_tuned = beta D
    A: {alpha: 0.4, beta: 0.2, gamma: 20.0}
    B: {alpha: 0.5, beta: 0.166, gamma: 20.0}
    C: {alpha: 0.5, beta: 0.166, gamma: 20.0}
    D: {alpha: 0.5, beta: 0.166, gamma: 0.0}   # "gamma was not required for Set D"

continuous:                      # section 3.3, table A.2 (stance only); bounds table 3.4
  ankle:
    stiffness_coeffs_Nm_per_rad: [80.0, 329.3717, -3209.4435, 14008.72, -15098.92]
    damping_coeffs_Nms_per_rad: [2.71, -52.46, 344.72, -818.08, 635.71]
    theta_ref_coeffs_rad: [0.06, -0.72, 1.30, 1.04, -3.54]
    bounds: {K_Nm_per_rad: [20.0, 250.0], D_Nms_per_rad: [0.1, 3.0], theta_ref_deg: [-12.0, 12.0]}
  knee:
    stiffness_coeffs_Nm_per_rad: [20.0, 2156.18, -4625.69, -4089.81, 9774.90]
    damping_coeffs_Nms_per_rad: [0.13, -2.82, 64.78, -139.05, 86.94]
    theta_ref_coeffs_rad: [0.03, 1.69, -6.62, 2.09, 10.47]
    bounds: {K_Nm_per_rad: [20.0, 250.0], D_Nms_per_rad: [0.1, 3.0], theta_ref_deg: [0.0, 40.0]}

discrete:                        # section 3.3.3: K, D = Comp1 / Comp2 of table A.3 combined with
  component_weights:             # these scalars (per kg, times body mass); theta_ref per state
    ankle: [-0.0601, 0.7977]
    knee: [-0.6, 1.315]
  reference_slope_deg: 0         # state reference angles: table 4.1 (post tuning) at 0 deg

slopes:                          # chapter 4
  basis_coeffs_per_kg:           # table A.3, c_0..c_4; stiffness Nm/rad/kg, damping Nms/rad/kg
    ankle:
      stiffness: {comp1: [0.66, 35.23, -160.63, 234.61, -108.61], comp2: [0.52, 14.63, -146.91, 493.56, -476.16]}
      damping: {comp1: [0.00, 0.58, -3.18, 5.75, -3.41], comp2: [0.01, -0.02, 0.36, -1.60, 1.75]}
    knee:
      stiffness: {comp1: [2.525, -27.672, 96.030, -74.669, -13.291], comp2: [2.317, 2.949, -8.480, -41.999, 77.418]}
      damping: {comp1: [0.001, -0.074, 1.622, -4.844, 3.905], comp2: [0.000, 0.866, -6.402, 16.146, -13.022]}
  weights:                       # table 4.2: w(psi) = sum_i c_i psi**i, psi = slope in deg;
    ankle:                       # downslope_only: the weight is 0 for psi >= 0
      w_K1: {coeffs: [-0.060, -0.137], downslope_only: true}
      w_K2: {coeffs: [0.84, 0.032], downslope_only: false}
      w_D1: {coeffs: [0.0, -0.05], downslope_only: true}
      w_D2: {coeffs: [0.5], downslope_only: false}
    knee:
      w_K1: {coeffs: [-0.270, 0.090, 0.005], downslope_only: false}
      w_K2: {coeffs: [1.106, -0.065, -0.001], downslope_only: false}
      w_D1: {coeffs: [-0.621, -0.002, 0.014, 0.001], downslope_only: false}
      w_D2: {coeffs: [1.118, -0.007, -0.003], downslope_only: false}
  tuning:                        # section 4.5, eq. 4.8-4.11
    alpha: 1.0
    alpha_downslope: 0.67
    beta: 1.0
    gamma: 50.0
  reference_angles_deg:          # table 4.1: ankle states 1..4, knee states 1..3; linear interpolation in slope
    slopes_deg: [-10, -5, 0, 5, 10]
    ankle_optimized: [[-0.03, -3.94, -5.56, 3.58], [-2.45, -5.30, -14.59, 2.75], [5.60, -11.06, -16.00, 0.84], [4.82, -14.78, -16.00, 0.75], [7.19, -15.0, -16.00, 6.37]]
    ankle_tuned: [[0.00, 2.50, -5.00, 0.00], [0.00, 0.50, -7.50, 0.00], [0.00, -2.00, -10.00, 2.00], [4.00, -2.00, -10.00, 4.00], [8.00, -2.00, -10.00, 8.00]]
    knee_optimized: [[8.90, 10.36, 30.00], [13.32, 14.21, 26.00], [10.26, 5.83, 13.86], [23.52, 15.80, 20.17], [36.00, 24.61, 20.00]]
    knee_tuned: [[11.97, 10.26, 16.33], [11.12, 8.04, 13.86], [10.26, 8.00, 13.86], [11.12, 8.04, 13.85], [11.97, 10.26, 13.85]]
