# Regression baseline: scenarios/waypoints_minsnap.yaml flown by pid. Tolerances are
# explained in README.md here: relative 1e-3 on tracking metrics (integrator error ~1e-6
# relative, platform round-off ~1e-12; a real regression moves them by percent), an absolute floor
# for metrics that are ~0. Refresh the values with: mambosim regress tests/baselines --update
scenario: ../../scenarios/waypoints_minsnap.yaml
controller: pid
metrics:
  rmse_x_m:            {value: 0.3619355487906022, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_y_m:            {value: 0.24119116824882036, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_z_m:            {value: 0.06291600386493772, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_3d_m:           {value: 0.43946438383777814, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  max_error_m:         {value: 0.7866572841557967, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  final_error_m:       {value: 0.22897386401494282, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_velocity_mps:   {value: 0.594020214301443, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rms_attitude_deg:    {value: 11.266874042482012, rel_tol: 1.0e-3, abs_tol: 1.0e-4}
  rms_thrust_n:        {value: 0.6208802729725904, rel_tol: 1.0e-4}
  rms_torque_nm:       {value: 3.806483421033215e-05, rel_tol: 1.0e-3, abs_tol: 1.0e-9}
  saturation_fraction: {value: 0, abs_tol: 2.0e-3}
  cvode_steps:         {value: 14389, rel_tol: 2.0e-2}
  cvode_rhs_evals:     {value: 34936, rel_tol: 2.0e-2}
