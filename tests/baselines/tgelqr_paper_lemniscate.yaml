# Regression baseline: scenarios/paper_lemniscate.yaml flown by tgelqr. Tolerances are
# explained in README.md here: relative 1e-3 on tracking metrics (integrator error ~1e-6
# relative, platform round-off ~1e-12; a real regression moves them by percent), an absolute floor
# for metrics that are ~0. Refresh the values with: mambosim regress tests/baselines --update
scenario: ../../scenarios/paper_lemniscate.yaml
controller: tgelqr
metrics:
  rmse_x_m:            {value: 0.00028106534348261794, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_y_m:            {value: 0.0015154863668550387, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_z_m:            {value: 0.0001195419914154976, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_3d_m:           {value: 0.0015459582604786164, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  max_error_m:         {value: 0.002518030971729441, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  final_error_m:       {value: 0.0015306535703425359, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_velocity_mps:   {value: 0.0014876032596621467, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rms_attitude_deg:    {value: 0.008274727230748194, rel_tol: 1.0e-3, abs_tol: 1.0e-4}
  rms_thrust_n:        {value: 0.619985744235642, rel_tol: 1.0e-4}
  rms_torque_nm:       {value: 3.1930931312299615e-06, rel_tol: 1.0e-3, abs_tol: 1.0e-9}
  saturation_fraction: {value: 0, abs_tol: 2.0e-3}
  cvode_steps:         {value: 6093, rel_tol: 2.0e-2}
  cvode_rhs_evals:     {value: 8208, rel_tol: 2.0e-2}
