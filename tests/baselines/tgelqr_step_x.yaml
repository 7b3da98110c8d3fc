# Regression baseline: scenarios/step_x.yaml flown by tgelqr. Tolerances are
# explained in README.md here: relative 1e-3 on tracking metrics (integrator error ~1e-6
# relative, platform round-off ~1e-12; a real regression moves them by percent), an absolute floor
# for metrics that are ~0. Refresh the values with: mambosim regress tests/baselines --update
scenario: ../../scenarios/step_x.yaml
controller: tgelqr
metrics:
  rmse_x_m:            {value: 0.2686332594155065, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_y_m:            {value: 0, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_z_m:            {value: 0.0017935049630096993, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_3d_m:           {value: 0.2686392464332997, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  max_error_m:         {value: 1, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  final_error_m:       {value: 0.004566352951913571, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_velocity_mps:   {value: 0.16755309428369128, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rms_attitude_deg:    {value: 0.7540376455893891, rel_tol: 1.0e-3, abs_tol: 1.0e-4}
  rms_thrust_n:        {value: 0.6180841839475618, rel_tol: 1.0e-4}
  rms_torque_nm:       {value: 9.892557606534329e-05, rel_tol: 1.0e-3, abs_tol: 1.0e-9}
  saturation_fraction: {value: 0, abs_tol: 2.0e-3}
  cvode_steps:         {value: 4697, rel_tol: 2.0e-2}
  cvode_rhs_evals:     {value: 5496, rel_tol: 2.0e-2}
