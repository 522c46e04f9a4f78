//! Contact force laws: the paper's compliant normal force and Stribeck
//! friction (SPEC §2), shared by the ground and the walls.
//!
//! Friction stiffness. With sgn(v) smoothed as tanh(v / v_eps), the friction
//! force has slope up to μ_s·F_n / v_eps near v = 0 — at the defaults about
//! 180 N·s/m per sphere, against sphere effective masses near 0.07 kg, so an
//! explicit step would need dt < 0.7 ms and even then ring. We treat that
//! slope implicitly instead: the force is divided by `1 + dt·c / m_eff`, where
//! c = −∂F/∂v is the local damping of the law and `m_eff` a lower bound on the
//! effective mass at the sphere (the isolated link's; joints only add to it).
//! This is one backward-Euler step of the linearised friction on that mass:
//! unconditionally stable, and identical to the explicit law once
//! `dt·c ≪ m_eff`, i.e. whenever the contact slides faster than a few v_eps.
//! The price is a slow creep under a sustained tangential load below μ_s
//! (≈ v_eps·atanh(F/(μ_s F_n)) + dt·F/m_eff; about 1 cm/s on a 24° slope, see the
//! `incline_*` tests), which a smoothed-sign law has at any dt.

use crate::config::ContactConfig;

/// Normal force (N, ≥ 0) for a penetration `depth_m` (> 0 when touching) and
/// a normal velocity `vel_mps` (positive when separating).
#[inline]
pub fn normal_force(c: &ContactConfig, depth_m: f64, vel_mps: f64) -> f64 {
    (c.stiffness_n_per_m * depth_m - c.damping_ns_per_m * vel_mps).max(0.0)
}

/// Friction force (N) along one tangential direction for a sliding velocity
/// `vel_mps`, a normal load `normal_n`, the sphere's effective mass (kg) and
/// the time step (s). Odd in `vel_mps`.
#[inline]
pub fn friction_force(c: &ContactConfig, vel_mps: f64, normal_n: f64, contact_mass_kg: f64, dt_s: f64) -> f64 {
    let v = vel_mps;
    let vs2 = c.stribeck_velocity_mps * c.stribeck_velocity_mps;
    let decay = (-(v * v) / vs2).exp();
    let coeff = c.mu_coulomb - (c.mu_coulomb - c.mu_static) * decay;
    let sign = (v / c.sign_smoothing_mps).tanh();
    let force = -coeff * normal_n * sign - c.mu_viscous_ns_per_m * v;
    // c = −∂force/∂v, clamped at 0 where the Stribeck dip makes it negative.
    let dcoeff = (c.mu_coulomb - c.mu_static) * decay * 2.0 * v / vs2;
    let dsign = (1.0 - sign * sign) / c.sign_smoothing_mps;
    let damping = (normal_n * (dcoeff * sign + coeff * dsign) + c.mu_viscous_ns_per_m).max(0.0);
    force / (1.0 + dt_s * damping / contact_mass_kg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_force_is_spring_damper_clamped_at_zero() {
        let c = ContactConfig::default();
        assert_eq!(normal_force(&c, 1e-3, 0.0), 20.0);
        assert!((normal_force(&c, 1e-3, -0.1) - 30.0).abs() < 1e-12);
        // Separating fast: the damper would pull, the clamp forbids sticking.
        assert_eq!(normal_force(&c, 1e-3, 1.0), 0.0);
    }

    #[test]
    fn friction_matches_paper_law_when_sliding() {
        let c = ContactConfig::default();
        // Far above v_s and v_eps: Coulomb + viscous, implicit factor ≈ 1.
        let f = friction_force(&c, 1.0, 10.0, 0.1, 1e-3);
        let expected = -(c.mu_coulomb * 10.0) - c.mu_viscous_ns_per_m;
        assert!((f - expected).abs() < 0.01 * expected.abs(), "{f} vs {expected}");
        assert_eq!(friction_force(&c, -1.0, 10.0, 0.1, 1e-3), -f);
        assert_eq!(friction_force(&c, 0.0, 10.0, 0.1, 1e-3), 0.0);
    }

    #[test]
    fn friction_peaks_near_static_coefficient() {
        // With a tiny dt the implicit factor vanishes and the law's peak is μ_s·F_n.
        let c = ContactConfig { mu_viscous_ns_per_m: 0.0, sign_smoothing_mps: 1e-4, ..Default::default() };
        let peak = (1..2000).map(|k| -friction_force(&c, k as f64 * 1e-5, 1.0, 1.0, 1e-9)).fold(0.0, f64::max);
        assert!((peak - c.mu_static).abs() < 0.01, "peak {peak}");
    }
}
