//! Material library and derived properties.
//!
//! Values are those of docs/physics.md#materials (reconstructed from the source study): the pad friction
//! material, grey cast iron and stainless steel discs. Poisson's ratio 0.3 is *assumed*
//! (not in the seed); cast-iron conductivity 48 W/(m K) is *derived* (it reproduces the
//! seed's σ = 0.83, diffusivity 0.057 m²/h and penetration time 0.1137 s). Case files
//! can override every value inline.
//!
//! Derived quantities:
//! - thermal diffusivity a = k / (ρ c), m²/s;
//! - thermal effusivity e = √(ρ c k);
//! - heat partition factor (seed eq. 6.22), the share of the friction heat entering the
//!   disc: σ = 1 / (1 + √(ρ_p c_p k_p / (ρ_d c_d k_d))) = e_d / (e_d + e_p);
//! - heat-penetration time t_b = L² / (5 a) for a wall of thickness L (seed).

use serde::{Deserialize, Serialize};

/// Thermal and elastic constants (SI). Elastic constants are optional: a pad needs none.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub name: String,
    /// ρ, kg/m³
    pub density: f64,
    /// c, J/(kg K)
    pub specific_heat: f64,
    /// k, W/(m K)
    pub conductivity: f64,
    /// E, Pa
    #[serde(default)]
    pub young_modulus: Option<f64>,
    /// ν, –
    #[serde(default)]
    pub poisson_ratio: Option<f64>,
    /// α, 1/K
    #[serde(default)]
    pub thermal_expansion: Option<f64>,
    /// Maximum service temperature T_max, K: an engineering limit above which the
    /// material's properties and integrity are no longer those assumed (not a melting
    /// point). A run whose peak exceeds it is flagged as doubtful.
    #[serde(default)]
    pub max_service_temperature: Option<f64>,
    /// Yield strength (0.2 % proof stress) R_p0.2, Pa, of a ductile material. A stress
    /// pass whose peak von Mises stress exceeds it is flagged (the elastic analysis no
    /// longer holds there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yield_strength: Option<f64>,
    /// Ultimate tensile strength R_m, Pa: the limit used for a brittle material without a
    /// yield point (grey cast iron), flagged like the yield strength.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength: Option<f64>,
}

/// A material property outside its physical range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("material `{material}`: `{key}` = {value} {reason}")]
pub struct MaterialError {
    pub material: String,
    pub key: &'static str,
    pub value: f64,
    pub reason: &'static str,
}

impl Material {
    /// Thermal diffusivity k/(ρc), m²/s.
    pub fn diffusivity(&self) -> f64 {
        self.conductivity / (self.density * self.specific_heat)
    }
    /// Thermal effusivity √(ρck), W s^½/(m² K).
    pub fn effusivity(&self) -> f64 {
        (self.density * self.specific_heat * self.conductivity).sqrt()
    }
    /// Heat-penetration time L²/(5a) through a thickness L (s).
    pub fn penetration_time(&self, thickness: f64) -> f64 {
        thickness * thickness / (5.0 * self.diffusivity())
    }
    /// Check that every given value is finite and in its physical range.
    pub fn validate(&self) -> Result<(), MaterialError> {
        let err = |key, value, reason| MaterialError {
            material: self.name.clone(),
            key,
            value,
            reason,
        };
        for (key, v) in [
            ("density", self.density),
            ("specific_heat", self.specific_heat),
            ("conductivity", self.conductivity),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(key, v, "must be finite and > 0"));
            }
        }
        if let Some(e) = self.young_modulus {
            if !(e.is_finite() && e > 0.0) {
                return Err(err("young_modulus", e, "must be finite and > 0 Pa"));
            }
        }
        if let Some(nu) = self.poisson_ratio {
            if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
                return Err(err("poisson_ratio", nu, "must lie in (-1, 0.5)"));
            }
        }
        if let Some(a) = self.thermal_expansion {
            if !a.is_finite() || a < 0.0 {
                return Err(err("thermal_expansion", a, "must be finite and >= 0 1/K"));
            }
        }
        for (key, v) in [
            ("yield_strength", self.yield_strength),
            ("tensile_strength", self.tensile_strength),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0 && v <= 1e11) {
                    return Err(err(key, v, "must be finite and in (0, 1e11] Pa"));
                }
            }
        }
        if let Some(t) = self.max_service_temperature {
            if !(t.is_finite() && t > 0.0 && t <= 1e4) {
                return Err(err(
                    "max_service_temperature",
                    t,
                    "must be finite and in (0, 10000] K",
                ));
            }
        }
        Ok(())
    }
}

/// Heat partition factor σ = 1/(1 + √(ρ_p c_p k_p/(ρ_d c_d k_d))) (seed eq. 6.22).
pub fn partition_factor(disc: &Material, pad: &Material) -> f64 {
    1.0 / (1.0 + pad.effusivity() / disc.effusivity())
}

/// The names in the built-in library.
pub const LIBRARY: [&str; 3] = ["cast_iron", "stainless_steel", "pad"];

/// A material of the built-in library by name.
///
/// Maximum service temperatures (engineering limits, not melting points; handbook
/// values for the use, rounded):
/// - `cast_iron` (grey cast iron brake disc): 973 K (700 °C); above it the pearlite
///   decomposes and the disc cracks and warps (melting is near 1470 K);
/// - `stainless_steel` (austenitic, e.g. 304): 1143 K (870 °C), the usual limit for
///   intermittent service in air (scaling), far below melting (~1700 K);
/// - `pad` (organic friction material): 623 K (350 °C); above it the resin binder
///   decomposes and the pad fades.
///
/// Strengths (minimum values of the material standards; the grades are assumed, the
/// source study names none; docs/physics.md#strength):
/// - `cast_iron`: grey cast iron EN-GJL-250 (the usual brake-disc grade), tensile strength
///   R_m ≥ 250 MPa (EN 1561); brittle, no yield strength;
/// - `stainless_steel`: type 304 (1.4301), yield strength R_p0.2 ≥ 205 MPa and tensile
///   strength R_m ≥ 515 MPa (ASTM A240, annealed plate and sheet);
/// - `pad`: none (no stress is solved in the pad).
pub fn library(name: &str) -> Option<Material> {
    let m = |name: &str,
             density,
             specific_heat,
             conductivity,
             e: Option<f64>,
             nu: Option<f64>,
             a: Option<f64>,
             t_max: f64| Material {
        name: name.to_string(),
        density,
        specific_heat,
        conductivity,
        young_modulus: e,
        poisson_ratio: nu,
        thermal_expansion: a,
        max_service_temperature: Some(t_max),
        yield_strength: None,
        tensile_strength: None,
    };
    match name {
        "cast_iron" => Some(Material {
            tensile_strength: Some(250e6),
            ..m(
                name,
                7228.0,
                419.0,
                48.0,
                Some(1.0e11),
                Some(0.3),
                Some(9e-6),
                973.0,
            )
        }),
        "stainless_steel" => Some(Material {
            yield_strength: Some(205e6),
            tensile_strength: Some(515e6),
            ..m(
                name,
                7800.0,
                460.0,
                25.0,
                Some(2.0e11),
                Some(0.3),
                Some(11e-6),
                1143.0,
            )
        }),
        "pad" => Some(m(name, 2592.0, 1465.0, 1.61, None, None, None, 623.0)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The source study's derived numbers (docs/physics.md#materials): σ 0.83 / 0.80, diffusivity 0.057 / 0.025 m²/h,
    /// penetration time 0.1137 / 0.2592 s for L = 3 mm.
    #[test]
    fn seed_derived_values() {
        let pad = library("pad").unwrap();
        let ci = library("cast_iron").unwrap();
        let ss = library("stainless_steel").unwrap();
        assert!((partition_factor(&ci, &pad) - 0.8298).abs() < 5e-4);
        assert!((partition_factor(&ss, &pad) - 0.7930).abs() < 5e-4);
        assert!((ci.diffusivity() * 3600.0 - 0.057).abs() < 5e-4);
        assert!((ss.diffusivity() * 3600.0 - 0.025).abs() < 5e-4);
        assert!((ci.penetration_time(0.003) - 0.1137).abs() < 5e-4);
        // the seed computed 0.2592 s from the rounded 0.025 m²/h; exact k/(ρc) gives 0.2583 s
        assert!((ss.penetration_time(0.003) - 0.2592).abs() < 1.5e-3);
    }

    #[test]
    fn validation_rejects_bad_values() {
        let mut m = library("cast_iron").unwrap();
        assert!(m.validate().is_ok());
        m.poisson_ratio = Some(0.5);
        assert_eq!(m.validate().unwrap_err().key, "poisson_ratio");
        m.poisson_ratio = Some(0.3);
        m.density = -1.0;
        assert_eq!(m.validate().unwrap_err().key, "density");
        for name in LIBRARY {
            assert!(library(name).unwrap().validate().is_ok());
        }
        assert!(library("unobtainium").is_none());
        m.density = 7228.0;
        m.max_service_temperature = Some(f64::NAN);
        assert_eq!(m.validate().unwrap_err().key, "max_service_temperature");
    }
}
