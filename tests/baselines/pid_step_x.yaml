# Regression baseline: scenarios/step_x.yaml flown by the Simulink-style PID. Tolerances are
# explained in README.md here: relative 1e-3 on tracking metrics (integrator error ~1e-6
# relative, platform round-off ~1e-12; a real regression moves them by percent), an absolute floor
# for metrics that are ~0. Refresh the values with: mambosim regress tests/baselines --update
scenario: ../../scenarios/step_x.yaml
controller: pid
metrics:
  rmse_x_m:            {value: 0.21470597854060242, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_y_m:            {value: 0, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_z_m:            {value: 0.002698914188025433, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_3d_m:           {value: 0.21472294092358168, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  max_error_m:         {value: 1, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  final_error_m:       {value: 0.00047256130036224016, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_velocity_mps:   {value: 0.3066025424521946, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rms_attitude_deg:    {value: 2.952084916255148, rel_tol: 1.0e-3, abs_tol: 1.0e-4}
  rms_thrust_n:        {value: 0.6188637301721852, rel_tol: 1.0e-4}
  rms_torque_nm:       {value: 0.0001269760446524219, rel_tol: 1.0e-3, abs_tol: 1.0e-9}
  saturation_fraction: {value: 0, abs_tol: 2.0e-3}
  cvode_steps:         {value: 5752, rel_tol: 2.0e-2}
  cvode_rhs_evals:     {value: 8637, rel_tol: 2.0e-2}
