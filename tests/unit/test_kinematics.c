/* Attitude kinematics: quaternion <-> Euler, the rotation matrix against Rz Ry Rx built
 * from elementary rotations, and a pure pitch rate integrated through +-90 deg, compared
 * with the closed-form rotation q(t) = [cos(q t/2), 0, sin(q t/2), 0]. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static const double PI = 3.14159265358979323846;

static void matmul3(double A[3][3], double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            C[i][j] = 0.0;
            for (int k = 0; k < 3; k++) C[i][j] += A[i][k] * B[k][j];
        }
}

/* R = Rz(psi) Ry(theta) Rx(phi), from the elementary rotations (independent of the model) */
static void euler_rotation(double phi, double theta, double psi, double R[3][3])
{
    double Rx[3][3] = {{1, 0, 0}, {0, cos(phi), -sin(phi)}, {0, sin(phi), cos(phi)}};
    double Ry[3][3] = {{cos(theta), 0, sin(theta)}, {0, 1, 0}, {-sin(theta), 0, cos(theta)}};
    double Rz[3][3] = {{cos(psi), -sin(psi), 0}, {sin(psi), cos(psi), 0}, {0, 0, 1}};
    double T[3][3];
    matmul3(Ry, Rx, T);
    matmul3(Rz, T, R);
}

static double max_abs_diff3(double A[3][3], double B[3][3])
{
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) d = fmax(d, fabs(A[i][j] - B[i][j]));
    return d;
}

static void test_euler_roundtrip(void)
{
    /* a grid of angles including the gimbal-lock neighbourhood and the exact +-90 deg */
    const double thetas[] = {-PI / 2, -PI / 2 + 1e-9, -1.3, -0.7, 0.0, 0.4, 1.2,
                             PI / 2 - 1e-7, PI / 2};
    double worst_R = 0.0, worst_ang = 0.0, worst_orth = 0.0;
    for (size_t it = 0; it < sizeof thetas / sizeof thetas[0]; it++)
        for (int ip = -3; ip <= 3; ip++)
            for (int is = -3; is <= 3; is++) {
                double phi = ip * 1.0, th = thetas[it], psi = is * 1.03;
                double q[4], R[3][3], Re[3][3];
                kin_euler_to_quat(phi, th, psi, q);
                CHECK_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-14,
                           "|q| of euler_to_quat");
                kin_rotation(q, R);
                euler_rotation(phi, th, psi, Re);
                worst_R = fmax(worst_R, max_abs_diff3(R, Re));
                /* orthonormal with det +1 */
                double RtR[3][3], Rt[3][3];
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) Rt[i][j] = R[j][i];
                matmul3(Rt, R, RtR);
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++)
                        worst_orth = fmax(worst_orth, fabs(RtR[i][j] - (i == j)));
                double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                             R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                             R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
                CHECK_NEAR(det, 1.0, 1e-13, "det R");
                /* back to Euler: the angles may differ (other branch, gimbal lock) but must
                   describe the same rotation; away from the lock they must be the inputs */
                double f2, t2, s2, R2[3][3];
                kin_quat_to_euler(q, &f2, &t2, &s2);
                CHECK(isfinite(f2) && isfinite(t2) && isfinite(s2), "NaN euler");
                CHECK(t2 >= -PI / 2 && t2 <= PI / 2, "theta %g outside [-pi/2, pi/2]", t2);
                euler_rotation(f2, t2, s2, R2);
                worst_R = fmax(worst_R, max_abs_diff3(R2, Re));
                if (fabs(th) < 1.5 && ip != -3 && ip != 3 && is != -3 && is != 3) {
                    /* |phi| < pi and |psi| < pi here, so the principal values are exact */
                    worst_ang = fmax(worst_ang, fabs(f2 - phi));
                    worst_ang = fmax(worst_ang, fabs(t2 - th));
                    worst_ang = fmax(worst_ang, fabs(s2 - psi));
                }
            }
    printf("euler round trip: max |R - RzRyRx| %.2e, max angle error %.2e, max |R^T R - I| %.2e\n",
           worst_R, worst_ang, worst_orth);
    CHECK(worst_R < 1e-9, "rotation mismatch %g", worst_R);
    CHECK(worst_ang < 1e-12, "angle round trip %g", worst_ang);
    CHECK(worst_orth < 1e-14, "orthonormality %g", worst_orth);

    /* the state helpers are the same conversions */
    double x[VEH_NSTATE], pos[3] = {1, 2, 3}, nu[6] = {1, 2, 3, 4, 5, 6}, f, t, s;
    vehicle_state_from_euler(x, pos, 0.3, -0.2, 2.5, nu);
    vehicle_state_euler(x, &f, &t, &s);
    CHECK_NEAR(f, 0.3, 1e-14, "state phi");
    CHECK_NEAR(t, -0.2, 1e-14, "state theta");
    CHECK_NEAR(s, 2.5, 1e-14, "state psi");
    CHECK(x[S_X] == 1 && x[S_Z] == 3 && x[S_U] == 1 && x[S_R] == 6 && x[S_DB] == 0,
          "state layout");
}

/* the quaternion rate must be the derivative of R: dR/dt = R S(w) */
static void test_rate_consistency(void)
{
    double q[4], dq[4], R[3][3], Rp[3][3], Rm[3][3], qp[4], qm[4];
    const double w[3] = {0.3, -0.7, 1.1}, h = 1e-6;
    kin_euler_to_quat(0.4, -0.3, 1.0, q);
    kin_quat_rate(q, w, dq);
    for (int i = 0; i < 4; i++) {
        qp[i] = q[i] + h * dq[i];
        qm[i] = q[i] - h * dq[i];
    }
    kin_rotation(q, R);
    kin_rotation(qp, Rp);
    kin_rotation(qm, Rm);
    double S[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    double RS[3][3];
    matmul3(R, S, RS);
    double worst = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            worst = fmax(worst, fabs((Rp[i][j] - Rm[i][j]) / (2 * h) - RS[i][j]));
    CHECK(worst < 1e-8, "dR/dt != R S(w): %g", worst);

    /* the norm pull is radial and restoring: it shrinks an oversized q, and only radially */
    double qb[4], dq0[4];
    for (int i = 0; i < 4; i++) qb[i] = 1.1 * q[i];
    const double zero[3] = {0, 0, 0};
    kin_quat_rate(qb, zero, dq0); /* at zero rate only the pull is left */
    double radial = 0.0;
    for (int i = 0; i < 4; i++) radial += dq0[i] * qb[i];
    CHECK(radial < 0.0, "pull does not reduce |q| > 1");
    for (int i = 1; i < 4; i++)
        CHECK_NEAR(dq0[i] / qb[i], dq0[0] / qb[0], 1e-12, "pull parallel to q");
}

/* pure pitch rate q = 0.5 rad/s held for 10 s: through +90 deg, over, and through -90 deg */
static void test_pitch_through_vertical(void)
{
    const double qrate = 0.5, w[3] = {0.0, qrate, 0.0}, dt = 1e-3, T = 10.0;
    double q[4] = {1, 0, 0, 0};
    double worst_norm = 0.0, worst_theta = 0.0, worst_q = 0.0, worst_R = 0.0;
    int nan_seen = 0, passed_pos = 0, passed_neg = 0;
    long n = (long)(T / dt + 0.5);
    for (long s = 1; s <= n; s++) {
        double k1[4], k2[4], k3[4], k4[4], t4[4];
        kin_quat_rate(q, w, k1);
        for (int i = 0; i < 4; i++) t4[i] = q[i] + 0.5 * dt * k1[i];
        kin_quat_rate(t4, w, k2);
        for (int i = 0; i < 4; i++) t4[i] = q[i] + 0.5 * dt * k2[i];
        kin_quat_rate(t4, w, k3);
        for (int i = 0; i < 4; i++) t4[i] = q[i] + dt * k3[i];
        kin_quat_rate(t4, w, k4);
        for (int i = 0; i < 4; i++) q[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);

        double t = s * dt, ang = qrate * t;
        double phi, theta, psi;
        kin_quat_to_euler(q, &phi, &theta, &psi);
        if (!isfinite(phi) || !isfinite(theta) || !isfinite(psi)) nan_seen++;
        worst_norm = fmax(worst_norm, fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] +
                                                q[3] * q[3]) - 1.0));
        /* the analytic pitch, wrapped into the Euler range [-pi/2, pi/2] */
        double theta_ref = asin(sin(ang));
        worst_theta = fmax(worst_theta, fabs(theta - theta_ref));
        const double qref[4] = {cos(0.5 * ang), 0.0, sin(0.5 * ang), 0.0};
        for (int i = 0; i < 4; i++) worst_q = fmax(worst_q, fabs(q[i] - qref[i]));
        /* the output angles, whatever branch, describe the true rotation Ry(ang) */
        double R2[3][3], Rref[3][3];
        euler_rotation(phi, theta, psi, R2);
        euler_rotation(0.0, ang, 0.0, Rref);
        worst_R = fmax(worst_R, max_abs_diff3(R2, Rref));
        if (ang > PI / 2) passed_pos = 1;
        if (ang > 3 * PI / 2) passed_neg = 1;
    }
    printf("pitch 0.5 rad/s x 10 s: max ||q|-1| %.2e, max theta error %.2e, max q error %.2e, "
           "max R error %.2e\n", worst_norm, worst_theta, worst_q, worst_R);
    CHECK(passed_pos && passed_neg, "did not pass through +-90 deg");
    CHECK(nan_seen == 0, "%d NaN outputs", nan_seen);
    CHECK(worst_norm < 1e-6, "|q| drift %g", worst_norm);
    CHECK(worst_theta < 1e-8, "theta error %g", worst_theta);
    CHECK(worst_q < 1e-10, "quaternion error %g", worst_q);
    CHECK(worst_R < 1e-8, "Euler output rotation error %g", worst_R);
}

/* the norm pull brings a drifted |q| back toward 1 and leaves the attitude alone */
static void test_norm_pull(void)
{
    double q[4], q0[4];
    kin_euler_to_quat(0.2, 0.3, -0.4, q0);
    for (int i = 0; i < 4; i++) q[i] = 1.05 * q0[i];
    const double w[3] = {0, 0, 0}, dt = 1e-2;
    for (int s = 0; s < 500; s++) { /* 5 s, explicit Euler is enough for a radial decay */
        double dq[4];
        kin_quat_rate(q, w, dq);
        for (int i = 0; i < 4; i++) q[i] += dt * dq[i];
    }
    double nrm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    CHECK(fabs(nrm - 1.0) < 1e-3, "pull left |q| = %.6f after 5 s", nrm);
    for (int i = 0; i < 4; i++) CHECK_NEAR(q[i] / nrm, q0[i], 1e-14, "attitude changed by pull");

    double qn[4];
    const double zero[4] = {0, 0, 0, 0}, bad[4] = {NAN, 0, 0, 0};
    kin_quat_normalise(zero, qn);
    CHECK(qn[0] == 1 && qn[1] == 0 && qn[2] == 0 && qn[3] == 0, "zero q -> identity");
    kin_quat_normalise(bad, qn);
    CHECK(qn[0] == 1 && isfinite(qn[1]), "NaN q -> identity");
}

int main(void)
{
    test_euler_roundtrip();
    test_rate_consistency();
    test_pitch_through_vertical();
    test_norm_pull();
    return tu_finish("test_kinematics");
}
