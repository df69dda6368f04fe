//! The seed thesis' own validation (docs/physics.md#seed-check; source Tables 6.7, 6.8): average disc temperature
//! rise from the kinetic energy of the stop.
//!
//! The vehicle's kinetic energy including the rotating wheel is ½ K₁ m V₁²
//! (K₁ = 1 + I_w/(mR²)); the rear brake takes half of it, KE_avg = ½·(½ K₁ m V₁²), and
//! stores it in the swept ring of disc under the pad, m_d = ρ_d A_p t (t = 0.006 m, the
//! full disc thickness), with no losses during the stop:
//!
//! ```text
//! ΔT_avg = KE_avg / (m_d c_d) = K₁ m V₁² / (4 ρ_d A_p t c_d).
//! ```

/// Full disc thickness used by the seed's check (m).
pub const SEED_DISC_THICKNESS: f64 = 0.006;

/// ΔT_avg (K) from the energy the rear disc takes per unit of heated volume: the stop
/// frees E = ½ K₁ m V₁² (vehicle and wheel); the rear brake takes E/2 into the volume
/// V = A_p t swept under the pad, whose heat capacity per volume is ρ_d c_d, so
///
/// ```text
/// e = (E/2) / V  (J/m³),   ΔT_avg = e / (ρ_d c_d).
/// ```
///
/// Written from the formula, independently of `cases`: SI inputs, `speed_mps` = V₁ in m/s,
/// `pad_area` = A_p = 2π r_e w, `thickness_total` = t (normally [`SEED_DISC_THICKNESS`]).
pub fn seed_average_rise(
    k1: f64,
    mass: f64,
    speed_mps: f64,
    rho_d: f64,
    c_d: f64,
    pad_area: f64,
    thickness_total: f64,
) -> f64 {
    let stop_energy = k1 * mass * speed_mps.powi(2) / 2.0;
    let rear_brake_energy = stop_energy / 2.0;
    let heated_volume = pad_area * thickness_total;
    let energy_per_volume = rear_brake_energy / heated_volume;
    let heat_capacity_per_volume = rho_d * c_d;
    energy_per_volume / heat_capacity_per_volume
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one surviving table value: cast iron, 191 kg, r = 110 mm, 40 km/h → 20.65 K.
    #[test]
    fn cast_iron_191_kg_40_kmh_gives_20_65_k() {
        let pad_area = 2.0 * std::f64::consts::PI * 0.110 * 0.025;
        let rise = seed_average_rise(
            1.1,
            191.0,
            40.0 / 3.6,
            7228.0,
            419.0,
            pad_area,
            SEED_DISC_THICKNESS,
        );
        assert!((rise - 20.65).abs() < 0.01, "ΔT_avg = {rise}");
    }
}
