# Regression baseline: scenarios/waypoints_minsnap.yaml flown by tgelqr. Tolerances are
# explained in README.md here: relative 1e-3 on tracking metrics (integrator error ~1e-6
# relative, platform round-off ~1e-12; a real regression moves them by percent), an absolute floor
# for metrics that are ~0. Refresh the values with: mambosim regress tests/baselines --update
scenario: ../../scenarios/waypoints_minsnap.yaml
controller: tgelqr
metrics:
  rmse_x_m:            {value: 0.0011527828176316392, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_y_m:            {value: 0.0013973510346642324, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_z_m:            {value: 0.0003445667084427407, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_3d_m:           {value: 0.0018439697273195691, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  max_error_m:         {value: 0.004034983020584243, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  final_error_m:       {value: 0.0005629555751464706, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rmse_velocity_mps:   {value: 0.0020250483319223123, rel_tol: 1.0e-3, abs_tol: 1.0e-6}
  rms_attitude_deg:    {value: 0.25600586987576335, rel_tol: 1.0e-3, abs_tol: 1.0e-4}
  rms_thrust_n:        {value: 0.618923607764473, rel_tol: 1.0e-4}
  rms_torque_nm:       {value: 3.784860822415113e-05, rel_tol: 1.0e-3, abs_tol: 1.0e-9}
  saturation_fraction: {value: 0, abs_tol: 2.0e-3}
  cvode_steps:         {value: 14143, rel_tol: 2.0e-2}
  cvode_rhs_evals:     {value: 33037, rel_tol: 2.0e-2}
