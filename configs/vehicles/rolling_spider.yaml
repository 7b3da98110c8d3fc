# Parrot Rolling Spider — the Mambo's direct predecessor, with the published parameters of Parrot's
# and MIT's RollingSpiderEdu toolbox (MIT licence): mdl_quadrotor.m (the toolbox's Robotics Toolbox
# quadrotor model, also compiled into its flight software's quad parameters) and
# ParameterIdentification.m (mass breakdown and inertia). The same rotors, motors and command map as
# the Mambo (configs/vehicles/mambo.yaml): b = 4.7200e-8 N/(rad/s)², k = 1.1393e-10 N·m/(rad/s)².
# Hover is then 0.1668 N per rotor, command ≈ 255.3, rotor speed ≈ 1880 rad/s. docs/hardware.md
# compares these with what the example flight log gives (mambosim fit).
name: rolling_spider
# mdl_quadrotor.m: quad.M = 0.068 kg. ParameterIdentification.m's breakdown: battery 11 g, frame
# 33 g, four motors 6 g each (68 g), plus two wheels of 4.65 g and a strut of 1.6 g (78.9 g with
# the wheels, which the published mass leaves out).
mass: 0.068                       # kg
# mdl_quadrotor.m: quad.J = diag(0.0686e-3, 0.092e-3, 0.1366e-3). ParameterIdentification.m's sum of
# boxes, cylinders and point masses at dx = dy = 0.043 m gives (6.859e-5, 8.918e-5, 1.366e-4) with
# the wheels (and (5.14e-5, 5.48e-5, 1.02e-4) without): the published J includes them.
inertia: [6.86e-5, 9.2e-5, 1.366e-4]   # kg·m², diagonal of J in B (FRD)
arm_length: 0.0624                # m, quad.d
rotor_height: -0.015876           # m, quad.h = −(6.5 + 9.376) mm
rotor_radius: 0.033               # m, quad.r
air_density: 1.184                # kg/m³, quad.rho
thrust_coefficient: 0.0107        # quad.Ct
torque_coefficient: 7.8264e-4     # quad.Cq = Ct·sqrt(Ct/2)
spin: [1, -1, 1, -1]              # Motordirections1 = [1 −1 1 −1]; rotors 1 FL, 2 FR, 3 RR, 4 RL
command_to_speed_sq: 13840.8      # quadEDT.motorcommandToW2_gain
command_min: 10                   # the flight software's Saturation5 lower limit
command_max: 500                  # quadEDT.motors_max
# Not published by the toolbox (its simulation uses a static map); the Mambo's assumed value, which
# mambosim fit estimates from the log (docs/hardware.md).
motor_time_constant: 0.015        # s
gravity: 9.81                     # m/s², quad.g
