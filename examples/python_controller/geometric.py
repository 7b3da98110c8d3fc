"""The geometric controller of examples/plugins/geometric.c, in Python: mambosim calls step() at
the control rate from its C++ loop. The arithmetic is geometric.c's, term by term, so the C plugin,
the C++ plugin and this class fly bit-identical runs.

    import mambosim
    from geometric import Geometric
    r = mambosim.run("scenarios/paper_lemniscate.yaml", controller=Geometric)
    r.metrics["rmse_position_3d_m"]

`controller=` takes the class (or any factory called as factory(model, control_period, **params))
or an instance; `mambosim.sweep(file, controller=Geometric, jobs=2)` flies it in worker processes.
"""
import math


class Geometric:
    """Position PD with acceleration feed-forward → force f_I; thrust −f·z_B; attitude error
    e_R = ½ vee(R_dᵀR − RᵀR_d); τ = J(−k_R e_R − k_ω ω) + ω × Jω (NED, FRD, thrust along −z_B)."""

    name = "geometric_py"

    def __init__(self, model, control_period, position_omega=2.0, position_zeta=0.9,
                 attitude_omega=20.0, attitude_zeta=0.8, altitude_ki=0.0):
        self.kp = position_omega * position_omega        # 1/s²
        self.kd = 2.0 * position_zeta * position_omega   # 1/s
        self.kr = attitude_omega * attitude_omega        # 1/s²
        self.kw = 2.0 * attitude_zeta * attitude_omega   # 1/s
        self.mass = model.mass
        self.gravity = model.gravity
        self.J = [float(v) for v in model.inertia.reshape(9)]  # row-major
        self.ki = altitude_ki                            # 1/s³: the altitude integrator, 0 = none
        self.ts = control_period
        self.z_int = 0.0

    def reset(self):
        self.z_int = 0.0

    def step(self, t, estimate, reference):
        p0, p1, p2 = estimate.p_I.tolist()
        v0, v1, v2 = estimate.v_I.tolist()
        w0, w1, w2 = estimate.w_B.tolist()
        qw, qx, qy, qz = estimate.q_IB.tolist()
        rp0, rp1, rp2 = reference.p_I.tolist()
        rv0, rv1, rv2 = reference.v_I.tolist()
        ra0, ra1, ra2 = reference.a_I.tolist()
        m, kp, kd = self.mass, self.kp, self.kd
        # The force the rotors must produce, in I: m (a_ref + kp (p_ref − p) + kd (v_ref − v) − g e3).
        f0 = m * (ra0 + kp * (rp0 - p0) + kd * (rv0 - v0))
        f1 = m * (ra1 + kp * (rp1 - p1) + kd * (rv1 - v1))
        f2 = m * (ra2 + kp * (rp2 - p2) + kd * (rv2 - v2) - self.gravity)
        if self.ki > 0.0:  # the altitude integrator, when on
            self.z_int = self.z_int + self.ts * (rp2 - p2)
            f2 = f2 + m * (self.ki * self.z_int)
        # R_IB of the normalised quaternion, row-major.
        n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        qw, qx, qy, qz = qw / n, qx / n, qy / n, qz / n
        R0 = 1.0 - 2.0 * (qy * qy + qz * qz)
        R1 = 2.0 * (qx * qy - qw * qz)
        R2 = 2.0 * (qx * qz + qw * qy)
        R3 = 2.0 * (qx * qy + qw * qz)
        R4 = 1.0 - 2.0 * (qx * qx + qz * qz)
        R5 = 2.0 * (qy * qz - qw * qx)
        R6 = 2.0 * (qx * qz - qw * qy)
        R7 = 2.0 * (qy * qz + qw * qx)
        R8 = 1.0 - 2.0 * (qx * qx + qy * qy)
        t_ = -(f0 * R2 + f1 * R5 + f2 * R8)
        thrust = t_ if t_ > 0.0 else 0.0
        # Desired attitude: −z_B along f, x_B towards the heading.
        n = math.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
        z0, z1, z2 = -f0 / n, -f1 / n, -f2 / n
        h0, h1 = math.cos(reference.yaw), math.sin(reference.yaw)
        y0, y1, y2 = -z2 * h1, z2 * h0, z0 * h1 - z1 * h0
        n = math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
        y0, y1, y2 = y0 / n, y1 / n, y2 / n
        x0, x1, x2 = y1 * z2 - y2 * z1, y2 * z0 - y0 * z2, y0 * z1 - y1 * z0
        # M = R_dᵀ R with R_d = [x_d y_d z_d]; e_R = ½ vee(M − Mᵀ): only five entries are needed.
        M1 = x0 * R1 + x1 * R4 + x2 * R7
        M2 = x0 * R2 + x1 * R5 + x2 * R8
        M3 = y0 * R0 + y1 * R3 + y2 * R6
        M5 = y0 * R2 + y1 * R5 + y2 * R8
        M6 = z0 * R0 + z1 * R3 + z2 * R6
        M7 = z0 * R1 + z1 * R4 + z2 * R7
        e0, e1, e2 = 0.5 * (M7 - M5), 0.5 * (M2 - M6), 0.5 * (M3 - M1)
        # τ = J (−k_R e_R − k_ω ω) + ω × J ω
        kr, kw = self.kr, self.kw
        u0, u1, u2 = -kr * e0 - kw * w0, -kr * e1 - kw * w1, -kr * e2 - kw * w2
        J = self.J
        Jw0 = J[0] * w0 + J[1] * w1 + J[2] * w2
        Jw1 = J[3] * w0 + J[4] * w1 + J[5] * w2
        Jw2 = J[6] * w0 + J[7] * w1 + J[8] * w2
        return (thrust,
                J[0] * u0 + J[1] * u1 + J[2] * u2 + (w1 * Jw2 - w2 * Jw1),
                J[3] * u0 + J[4] * u1 + J[5] * u2 + (w2 * Jw0 - w0 * Jw2),
                J[6] * u0 + J[7] * u1 + J[8] * u2 + (w0 * Jw1 - w1 * Jw0))
