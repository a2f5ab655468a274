//! The benchmark's reference structures (cases 1–4), their partitioning into numerical and
//! physical substructures, and the El Centro record it ships.

use std::path::{Path, PathBuf};

use rild_structures::{GroundMotion, MatricesConfig, ModelConfig, Structure, StructureFile};
use serde::Deserialize;

use rild_rths::RthsError;

/// Mass of the physical substructure (the first story), `m_e` (kg).
pub const SPECIMEN_MASS_KG: f64 = 29.13;
/// Stiffness of the physical substructure, `k_e` (N/m), nominal.
pub const SPECIMEN_STIFFNESS_N_PER_M: f64 = 1.19e6;
/// Damping ratio of the physical substructure: `c_e = 2·0.0097·sqrt(k_e m_e)`.
pub const SPECIMEN_DAMPING_RATIO: f64 = 0.0097;

/// A 3×3 matrix, row-major, SI units.
pub type Matrix3 = [[f64; 3]; 3];

/// The folder holding the benchmark's data in this repository (`fixtures/rths-benchmark/`).
pub fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/rths-benchmark")
}

/// One reference structure: the 3-story frame condensed to 3 DOF (floor 1 at index 0).
#[derive(Clone, Debug, PartialEq)]
pub struct BuildingCase {
    /// Case number, 1–4.
    pub number: usize,
    /// Mass matrix `M` (kg).
    pub mass_kg: Matrix3,
    /// Stiffness matrix `K` (N/m).
    pub stiffness_n_per_m: Matrix3,
    /// Modal damping ratios, mode 1 first.
    pub modal_damping_ratios: [f64; 3],
    /// Damping matrix `C` (N·s/m) built here from the modal damping ratios:
    /// `C = M Φ diag(2 ζ_j ω_j) Φᵀ M` with mass-normalised modes `Φ`.
    pub damping_n_s_per_m: Matrix3,
    /// Natural frequencies of the undamped modes (Hz), ascending.
    pub natural_frequencies_hz: [f64; 3],
}

#[derive(Deserialize)]
struct CasesFile {
    cases: std::collections::BTreeMap<String, CaseEntry>,
}

#[derive(Deserialize)]
struct CaseEntry {
    mass_kg: Matrix3,
    stiffness_n_per_m: Matrix3,
    modal_damping_ratios: [f64; 3],
}

impl BuildingCase {
    /// Builds a case from `M`, `K` and modal damping ratios, validating them (`M` symmetric
    /// positive definite, `K` symmetric with positive eigenvalues, `0 ≤ ζ < 1`).
    ///
    /// ```
    /// use rild_studies::benchmark::cases::BuildingCase;
    /// let m = [[1000.0, 0.0, 0.0], [0.0, 1000.0, 0.0], [0.0, 0.0, 1000.0]];
    /// let k = [[2e6, -1e6, 0.0], [-1e6, 2e6, -1e6], [0.0, -1e6, 1e6]];
    /// let case = BuildingCase::new(1, m, k, [0.05; 3]).unwrap();
    /// assert!(case.natural_frequencies_hz[0] > 0.0);
    /// ```
    pub fn new(
        number: usize,
        mass_kg: Matrix3,
        stiffness_n_per_m: Matrix3,
        modal_damping_ratios: [f64; 3],
    ) -> Result<Self, RthsError> {
        let bad = |parameter: &'static str, value: f64, reason: &'static str| RthsError::Parameter {
            parameter,
            value,
            reason,
        };
        for (name, m) in [("mass_kg", &mass_kg), ("stiffness_n_per_m", &stiffness_n_per_m)] {
            if let Some(v) = m.iter().flatten().find(|v| !v.is_finite()) {
                return Err(bad(
                    if name == "mass_kg" { "case.mass_kg" } else { "case.stiffness_n_per_m" },
                    *v,
                    "must be finite",
                ));
            }
            let scale = m.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
            for i in 0..3 {
                for j in 0..i {
                    if (m[i][j] - m[j][i]).abs() > 1e-9 * scale {
                        let parameter =
                            if name == "mass_kg" { "case.mass_kg" } else { "case.stiffness_n_per_m" };
                        return Err(bad(
                            parameter,
                            m[i][j] - m[j][i],
                            "must be symmetric (value is the asymmetry)",
                        ));
                    }
                }
            }
        }
        if let Some(z) = modal_damping_ratios.iter().find(|z| !(z.is_finite() && (0.0..1.0).contains(*z))) {
            return Err(bad("case.modal_damping_ratios", *z, "must lie in [0, 1)"));
        }
        let l = cholesky(&mass_kg)
            .ok_or_else(|| bad("case.mass_kg", mass_kg[0][0], "must be positive definite"))?;
        // A = L⁻¹ K L⁻ᵀ is symmetric with the eigenvalues ω² and eigenvectors Y; Φ = L⁻ᵀ Y is
        // mass-normalised, so M Φ = L Y and C = L Y diag(2ζω) Yᵀ Lᵀ.
        let x = lower_solve(&l, &stiffness_n_per_m);
        let a = lower_solve(&l, &transpose(&x));
        let (w2, y) = symmetric_eigen(&a);
        if let Some(v) = w2.iter().find(|v| !(**v > 0.0)) {
            return Err(bad(
                "case.stiffness_n_per_m",
                *v,
                "must be positive definite (value is an eigenvalue ω²)",
            ));
        }
        let omega = w2.map(f64::sqrt);
        let ly = matmul(&l, &y);
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] =
                    (0..3).map(|m| ly[i][m] * 2.0 * modal_damping_ratios[m] * omega[m] * ly[j][m]).sum();
            }
        }
        Ok(Self {
            number,
            mass_kg,
            stiffness_n_per_m,
            modal_damping_ratios,
            damping_n_s_per_m: c,
            natural_frequencies_hz: omega.map(|w| w / (2.0 * core::f64::consts::PI)),
        })
    }

    /// Reads every case from the benchmark's `building-cases.json` (keys `case_1` … `case_4`,
    /// each with `mass_kg`, `stiffness_n_per_m`, `modal_damping_ratios`; its shipped damping
    /// matrix is not used, `C` is rebuilt from the ratios). Cases come back in number order.
    pub fn load_all(path: &Path) -> Result<Vec<Self>, RthsError> {
        let scenario = |message: String| RthsError::Scenario { path: path.to_owned(), message };
        let text = rild_structures::input::read_text(path).map_err(|e| scenario(e.to_string()))?;
        let file: CasesFile = serde_json::from_str(&text).map_err(|e| scenario(e.to_string()))?;
        let mut cases = Vec::with_capacity(file.cases.len());
        for (key, entry) in &file.cases {
            let number = key
                .strip_prefix("case_")
                .and_then(|n| n.parse::<usize>().ok())
                .ok_or_else(|| scenario(format!("cases.{key}: key must be case_<number>")))?;
            let case = Self::new(number, entry.mass_kg, entry.stiffness_n_per_m, entry.modal_damping_ratios)
                .map_err(|e| scenario(format!("cases.{key}: {e}")))?;
            cases.push(case);
        }
        cases.sort_by_key(|c| c.number);
        if cases.is_empty() {
            return Err(scenario("no cases".to_owned()));
        }
        Ok(cases)
    }

    /// The four benchmark cases from [`fixtures_dir`].
    pub fn standard() -> Result<Vec<Self>, RthsError> {
        Self::load_all(&fixtures_dir().join("building-cases.json"))
    }

    /// The numerical substructure: this reference structure minus the physical first story
    /// (`m_e`, `c_e`, `k_e` removed from the (1,1) entries).
    pub fn partition(&self) -> Result<Partition, RthsError> {
        let m_e = SPECIMEN_MASS_KG;
        let k_e = SPECIMEN_STIFFNESS_N_PER_M;
        let c_e = 2.0 * SPECIMEN_DAMPING_RATIO * (k_e * m_e).sqrt();
        let mut numerical = (self.mass_kg, self.damping_n_s_per_m, self.stiffness_n_per_m);
        numerical.0[0][0] -= m_e;
        numerical.1[0][0] -= c_e;
        numerical.2[0][0] -= k_e;
        if cholesky(&numerical.0).is_none() {
            return Err(RthsError::Parameter {
                parameter: "case.mass_kg",
                value: numerical.0[0][0],
                reason: "numerical substructure mass (reference minus m_e) must stay positive definite",
            });
        }
        Ok(Partition {
            mass_kg: numerical.0,
            damping_n_s_per_m: numerical.1,
            stiffness_n_per_m: numerical.2,
            specimen_mass_kg: m_e,
            specimen_damping_n_s_per_m: c_e,
            specimen_stiffness_n_per_m: k_e,
        })
    }
}

impl BuildingCase {
    /// The reference structure as a rild-structures model (`M`, the rebuilt `C`, `K`; ground
    /// influence 1 on every floor), for its integrators.
    ///
    /// ```
    /// let case = rild_studies::benchmark::BuildingCase::standard().unwrap().remove(0);
    /// assert_eq!(case.structure().unwrap().dof_count(), 3);
    /// ```
    pub fn structure(&self) -> Result<Structure, RthsError> {
        matrices_structure(
            format!("rths-benchmark-case-{}", self.number),
            format!("RTHS benchmark case {}: the reference 3-DOF structure", self.number),
            [&self.mass_kg, &self.damping_n_s_per_m, &self.stiffness_n_per_m],
        )
    }
}

/// A reference structure split into its numerical substructure and the physical first story.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Partition {
    /// Numerical substructure mass `M_n = M − m_e e₁e₁ᵀ` (kg).
    pub mass_kg: Matrix3,
    /// Numerical substructure damping `C_n = C − c_e e₁e₁ᵀ` (N·s/m).
    pub damping_n_s_per_m: Matrix3,
    /// Numerical substructure stiffness `K_n = K − k_e e₁e₁ᵀ` (N/m).
    pub stiffness_n_per_m: Matrix3,
    /// `m_e` (kg).
    pub specimen_mass_kg: f64,
    /// `c_e` (N·s/m).
    pub specimen_damping_n_s_per_m: f64,
    /// `k_e` (N/m).
    pub specimen_stiffness_n_per_m: f64,
}

impl Partition {
    /// The numerical substructure as a rild-structures model (`M_n`, `C_n`, `K_n`; its ground
    /// term is completed by [`super::substructure::Substructure`]).
    pub fn structure(&self) -> Result<Structure, RthsError> {
        matrices_structure(
            "rths-benchmark-numerical-substructure".to_owned(),
            "RTHS benchmark numerical substructure: the reference minus the physical first story".to_owned(),
            [&self.mass_kg, &self.damping_n_s_per_m, &self.stiffness_n_per_m],
        )
    }
}

/// A 3-DOF rild-structures model from `[M, C, K]`; floors are labelled 1–3, so recorder
/// columns read `x_2_m` for floor 2.
fn matrices_structure(
    name: String,
    description: String,
    [m, c, k]: [&Matrix3; 3],
) -> Result<Structure, RthsError> {
    let rows = |a: &Matrix3| a.iter().map(|r| r.to_vec()).collect();
    let file = StructureFile {
        name,
        description,
        model: ModelConfig::Matrices(MatricesConfig {
            dof_labels: Vec::new(),
            mass_kg: rows(m),
            damping_n_s_per_m: rows(c),
            stiffness_n_per_m: rows(k),
            influence: Vec::new(),
            links: Vec::new(),
        }),
    };
    // The structure error names the field and the value that failed validation.
    Structure::from_file(&file)
        .map_err(|e| RthsError::Component { component: "benchmark structure", message: e.to_string() })
}

/// The benchmark's El Centro 1940 NS record (unscaled, 0.02 s, m/s²) from [`fixtures_dir`],
/// in the shared record format that `rild_structures::GroundMotion` reads.
///
/// ```
/// let r = rild_studies::benchmark::cases::el_centro().unwrap();
/// assert_eq!((r.dt_s, r.acceleration_m_per_s2.len()), (0.02, 2060));
/// ```
pub fn el_centro() -> Result<GroundMotion, RthsError> {
    // The record error already names the file and the line.
    GroundMotion::read_shared(&fixtures_dir().join("elcentro-1940-ns.txt"))
        .map_err(|e| RthsError::Component { component: "El Centro record", message: e.to_string() })
}

fn cholesky(m: &Matrix3) -> Option<Matrix3> {
    let mut l = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let s: f64 = m[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if !(s > 0.0) {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// `L⁻¹ B` by forward substitution.
fn lower_solve(l: &Matrix3, b: &Matrix3) -> Matrix3 {
    let mut x = [[0.0; 3]; 3];
    for c in 0..3 {
        for i in 0..3 {
            let s: f64 = b[i][c] - (0..i).map(|k| l[i][k] * x[k][c]).sum::<f64>();
            x[i][c] = s / l[i][i];
        }
    }
    x
}

fn transpose(a: &Matrix3) -> Matrix3 {
    let mut t = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            t[j][i] = a[i][j];
        }
    }
    t
}

fn matmul(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Eigenvalues (ascending) and orthonormal eigenvectors (columns) of a symmetric 3×3 matrix by
/// cyclic Jacobi rotations, which converge quadratically and keep the vectors orthonormal.
fn symmetric_eigen(a: &Matrix3) -> ([f64; 3], Matrix3) {
    let mut a = *a;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..50 {
        let off: f64 = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let diag: f64 = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-32 * diag {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.map(|i| a[i][i]);
    let mut vectors = [[0.0; 3]; 3];
    for (col, &i) in order.iter().enumerate() {
        for r in 0..3 {
            vectors[r][col] = v[r][i];
        }
    }
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises_a_symmetric_matrix() {
        let a = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 3.0]];
        let (w, v) = symmetric_eigen(&a);
        for j in 0..3 {
            for i in 0..3 {
                let av: f64 = (0..3).map(|k| a[i][k] * v[k][j]).sum();
                assert!((av - w[j] * v[i][j]).abs() < 1e-13, "A v = λ v fails for mode {j}");
            }
        }
        assert!(w[0] < w[1] && w[1] < w[2]);
    }
}
