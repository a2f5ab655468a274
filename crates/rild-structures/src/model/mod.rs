//! Structure fixtures: the RON schema, its validation, and the assembled model.
//!
//! A fixture file holds one [`StructureFile`]. Loading parses it, validates every number
//! (errors name the file, the field path and the value), converts table units to SI and
//! assembles `M`, `C`, `K`, the influence vector and the list of [`Link`]s (stories, or the
//! suspension and tire of the quarter car) across which devices can be placed.

use std::path::{Path, PathBuf};

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::StructureError;

/// One structure fixture file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StructureFile {
    /// Short name, the one it is loaded by (`base-isolated-5story`).
    pub name: String,
    /// What the model is and where its numbers come from.
    pub description: String,
    /// The model itself.
    pub model: ModelConfig,
}

/// The kinds of model a fixture may hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ModelConfig {
    /// Single degree of freedom on the ground.
    Sdof(SdofConfig),
    /// Shear building assembled from a story table.
    ShearBuilding(ShearBuildingConfig),
    /// Two-mass quarter car (theory.md §8).
    QuarterCar(QuarterCarConfig),
    /// General mass, damping and stiffness matrices.
    Matrices(MatricesConfig),
}

/// Stiffness of an SDOF, given directly or through its natural frequency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SdofStiffness {
    /// Stiffness in N/m.
    NPerM(f64),
    /// Undamped natural frequency in Hz; `k = m (2π f)²`.
    NaturalFrequencyHz(f64),
}

/// Inherent damping of an SDOF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SdofDamping {
    /// Fraction of critical damping `ζ` (0.024 for 2.4 %); `c = 2ζ√(km)`.
    RatioOfCritical(f64),
    /// Viscous coefficient in N·s/m.
    NSPerM(f64),
}

/// SDOF on the ground: one DOF labelled `1`, one link (story `1`) to the ground.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SdofConfig {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Stiffness to the ground.
    pub stiffness: SdofStiffness,
    /// Inherent damping.
    pub damping: SdofDamping,
}

/// Units of the three columns of a story table, as strings: an optional factor (`1e5`,
/// `10^5`) followed by a base unit. Mass: `kg`, `t`; stiffness: `N/m`, `kN/m`, `MN/m`;
/// damping: `N*s/m`, `kN*s/m`, `MN*s/m` (`·` may replace `*`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoryUnits {
    /// Unit of the mass column, e.g. `"kg"` or `"1e3 kg"`.
    pub mass: String,
    /// Unit of the stiffness column, e.g. `"kN/m"` or `"1e5 kN/m"`.
    pub stiffness: String,
    /// Unit of the damping column, e.g. `"kN*s/m"` or `"1e2 kN*s/m"`.
    pub damping: String,
}

/// One row of a story table: the floor mass and the story below it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoryRow {
    /// Floor mass, in [`StoryUnits::mass`].
    pub mass: f64,
    /// Story stiffness, in [`StoryUnits::stiffness`].
    pub stiffness: f64,
    /// Story viscous damping, in [`StoryUnits::damping`].
    pub damping: f64,
}

/// Shear building: row `i` is floor `first_floor + i` and the story under it, which connects
/// it to the floor below (the ground for the first row).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearBuildingConfig {
    /// Number of the lowest floor as printed (0 for a base mat, 1 otherwise). Floors and
    /// stories are labelled by these numbers in outputs and device specs.
    #[serde(default = "one")]
    pub first_floor: i64,
    /// Units of the columns.
    pub units: StoryUnits,
    /// Story rows from the ground up.
    pub stories: Vec<StoryRow>,
    /// Optional factor per story applied to the damping column (empty: all 1). Lets a fixture
    /// keep a printed column and state the correction explicitly.
    #[serde(default)]
    pub damping_scale: Vec<f64>,
}

fn one() -> i64 {
    1
}

/// Quarter car. DOF order is that of theory.md §8, `q = [z_s − z_r, z_u − z_r]`
/// (coordinates relative to the road), so the road acceleration enters like a ground
/// acceleration with influence vector `[1, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuarterCarConfig {
    /// Sprung mass `m_s` (kg).
    pub sprung_mass_kg: f64,
    /// Unsprung mass `m_u` (kg).
    pub unsprung_mass_kg: f64,
    /// Suspension stiffness `k_s` (N/m).
    pub suspension_stiffness_n_per_m: f64,
    /// Suspension damping `c_s` (N·s/m).
    pub suspension_damping_n_s_per_m: f64,
    /// Tire stiffness `k_t` (N/m).
    pub tire_stiffness_n_per_m: f64,
    /// Tire damping (N·s/m), usually 0.
    #[serde(default)]
    pub tire_damping_n_s_per_m: f64,
}

/// A connection between two DOFs (or a DOF and the ground) in a [`MatricesConfig`], across
/// which devices can be placed. It is not added to `K`: the matrices already hold it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkConfig {
    /// Label used by device specs.
    pub label: String,
    /// Index (0-based) of the lower DOF, or `None` for the ground.
    pub lower: Option<usize>,
    /// Index (0-based) of the upper DOF.
    pub upper: usize,
    /// Stiffness the link represents (N/m): the `k` in a loss factor `η k`.
    pub stiffness_n_per_m: f64,
}

/// General matrices in SI units, row-major.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MatricesConfig {
    /// DOF labels (empty: `1`, `2`, …).
    #[serde(default)]
    pub dof_labels: Vec<String>,
    /// Mass matrix (kg), symmetric positive definite.
    pub mass_kg: Vec<Vec<f64>>,
    /// Damping matrix (N·s/m), symmetric positive semi-definite.
    pub damping_n_s_per_m: Vec<Vec<f64>>,
    /// Stiffness matrix (N/m), symmetric positive semi-definite.
    pub stiffness_n_per_m: Vec<Vec<f64>>,
    /// Influence vector of the ground acceleration (empty: all ones).
    #[serde(default)]
    pub influence: Vec<f64>,
    /// Device locations.
    #[serde(default)]
    pub links: Vec<LinkConfig>,
}

/// A connection across which a device can act: a story of a building, the suspension or the
/// tire of the quarter car. Its pattern vector `b` has `+1` at `upper` and `−1` at `lower`
/// (if any), so its drift is `bᵀx`, and a device force `f` across it (positive when it pulls
/// the upper DOF back, like a spring force `k·drift`) enters the equations as `+b f` on the
/// left-hand side.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Label (story number as printed, or `suspension` / `tire`).
    pub label: String,
    /// Lower DOF index, `None` for the ground.
    pub lower: Option<usize>,
    /// Upper DOF index.
    pub upper: usize,
    /// Stiffness of the link (N/m), the `k` of a loss factor `ηk`.
    pub stiffness_n_per_m: f64,
    /// Viscous damping of the link itself (N·s/m).
    pub damping_n_s_per_m: f64,
}

/// An assembled linear structure `M ẍ + C ẋ + K x = −M ι ẍ_g`, SI units, `x` relative to the
/// ground.
#[derive(Clone, Debug)]
pub struct Structure {
    name: String,
    description: String,
    dof_labels: Vec<String>,
    mass: Mat<f64>,
    damping: Mat<f64>,
    stiffness: Mat<f64>,
    influence: Vec<f64>,
    links: Vec<Link>,
}

const MEMORY: &str = "<memory>";

impl StructureFile {
    /// Parses RON text; `file` is used in error messages only.
    pub fn from_ron(text: &str, file: &Path) -> Result<Self, StructureError> {
        ron::from_str(text)
            .map_err(|e| StructureError::Parse { file: file.to_path_buf(), message: e.to_string() })
    }

    /// Reads and parses a fixture file.
    pub fn read(path: &Path) -> Result<Self, StructureError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| StructureError::Io { file: path.to_path_buf(), source })?;
        Self::from_ron(&text, path)
    }

    /// Validates and assembles; `file` names the source in error messages.
    pub fn build(&self, file: &Path) -> Result<Structure, StructureError> {
        let v = Validator { file };
        let name = self.name.clone();
        let description = self.description.clone();
        match &self.model {
            ModelConfig::Sdof(c) => c.assemble(&v, name, description),
            ModelConfig::ShearBuilding(c) => c.assemble(&v, name, description),
            ModelConfig::QuarterCar(c) => c.assemble(&v, name, description),
            ModelConfig::Matrices(c) => c.assemble(&v, name, description),
        }
    }
}

struct Validator<'a> {
    file: &'a Path,
}

impl Validator<'_> {
    fn err(&self, field: &str, value: &impl ToString, reason: &str) -> StructureError {
        StructureError::Invalid {
            file: self.file.to_path_buf(),
            field: field.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    fn positive(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if !value.is_finite() {
            Err(self.err(field, &value, "must be finite"))
        } else if value <= 0.0 {
            Err(self.err(field, &value, "must be positive"))
        } else {
            Ok(value)
        }
    }

    fn non_negative(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if !value.is_finite() {
            Err(self.err(field, &value, "must be finite"))
        } else if value < 0.0 {
            Err(self.err(field, &value, "must not be negative"))
        } else {
            Ok(value)
        }
    }

    fn finite(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if value.is_finite() { Ok(value) } else { Err(self.err(field, &value, "must be finite")) }
    }

    /// Parses `"[factor] base"` against a table of base units and SI factors.
    fn unit(&self, field: &str, text: &str, table: &[(&str, f64)]) -> Result<f64, StructureError> {
        let accepted = || {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            format!("expected an optional factor (1e5 or 10^5) and one of {}", names.join(", "))
        };
        let tokens: Vec<&str> = text.split_whitespace().collect();
        let (factor, base) = match tokens.as_slice() {
            [base] => (1.0, *base),
            [factor, base] => {
                let f = if let Some(exp) = factor.strip_prefix("10^") {
                    exp.parse::<i32>().ok().map(|e| 10f64.powi(e))
                } else {
                    factor.parse::<f64>().ok()
                };
                match f {
                    Some(f) if f.is_finite() && f > 0.0 => (f, *base),
                    _ => return Err(self.err(field, &format!("{text:?}"), &accepted())),
                }
            }
            _ => return Err(self.err(field, &format!("{text:?}"), &accepted())),
        };
        let base = base.replace('·', "*");
        table
            .iter()
            .find(|(n, _)| *n == base)
            .map(|(_, si)| factor * si)
            .ok_or_else(|| self.err(field, &format!("{text:?}"), &accepted()))
    }
}

const MASS_UNITS: &[(&str, f64)] = &[("kg", 1.0), ("t", 1e3)];
const STIFFNESS_UNITS: &[(&str, f64)] = &[("N/m", 1.0), ("kN/m", 1e3), ("MN/m", 1e6)];
const DAMPING_UNITS: &[(&str, f64)] = &[("N*s/m", 1.0), ("kN*s/m", 1e3), ("MN*s/m", 1e6)];

impl SdofConfig {
    fn assemble(
        &self,
        v: &Validator,
        name: String,
        description: String,
    ) -> Result<Structure, StructureError> {
        let m = v.positive("model.mass_kg", self.mass_kg)?;
        let k = match self.stiffness {
            SdofStiffness::NPerM(k) => v.positive("model.stiffness.NPerM", k)?,
            SdofStiffness::NaturalFrequencyHz(f) => {
                let w = 2.0 * std::f64::consts::PI * v.positive("model.stiffness.NaturalFrequencyHz", f)?;
                m * w * w
            }
        };
        let c = match self.damping {
            SdofDamping::RatioOfCritical(z) => {
                2.0 * v.non_negative("model.damping.RatioOfCritical", z)? * (k * m).sqrt()
            }
            SdofDamping::NSPerM(c) => v.non_negative("model.damping.NSPerM", c)?,
        };
        Ok(Structure::chain(name, description, &["1".into()], &[m], &[("1".into(), k, c)]))
    }
}

impl ShearBuildingConfig {
    fn assemble(
        &self,
        v: &Validator,
        name: String,
        description: String,
    ) -> Result<Structure, StructureError> {
        let mu = v.unit("model.units.mass", &self.units.mass, MASS_UNITS)?;
        let ku = v.unit("model.units.stiffness", &self.units.stiffness, STIFFNESS_UNITS)?;
        let cu = v.unit("model.units.damping", &self.units.damping, DAMPING_UNITS)?;
        if self.stories.is_empty() {
            return Err(v.err("model.stories", &"[]", "needs at least one story"));
        }
        if !self.damping_scale.is_empty() && self.damping_scale.len() != self.stories.len() {
            return Err(v.err(
                "model.damping_scale",
                &format!("{} entries", self.damping_scale.len()),
                &format!("must be empty or have one entry per story ({})", self.stories.len()),
            ));
        }
        let mut masses = Vec::with_capacity(self.stories.len());
        let mut links = Vec::with_capacity(self.stories.len());
        let mut labels = Vec::with_capacity(self.stories.len());
        for (i, row) in self.stories.iter().enumerate() {
            let m = v.positive(&format!("model.stories[{i}].mass"), row.mass)? * mu;
            let k = v.positive(&format!("model.stories[{i}].stiffness"), row.stiffness)? * ku;
            let mut c = v.non_negative(&format!("model.stories[{i}].damping"), row.damping)? * cu;
            if let Some(&s) = self.damping_scale.get(i) {
                c *= v.non_negative(&format!("model.damping_scale[{i}]"), s)?;
            }
            let label = self.first_floor.saturating_add(i64::try_from(i).unwrap_or(i64::MAX)).to_string();
            masses.push(m);
            links.push((label.clone(), k, c));
            labels.push(label);
        }
        Ok(Structure::chain(name, description, &labels, &masses, &links))
    }

    /// The sub-building made of rows `range` (0-based row indices), its lowest story now on
    /// the ground and floors above the range removed. Used to check design intents such as
    /// "superstructure alone, fixed base".
    ///
    /// ```
    /// # use rild_structures::{ShearBuildingConfig, StoryRow, StoryUnits};
    /// let row = StoryRow { mass: 1.0, stiffness: 1.0, damping: 0.0 };
    /// let units = StoryUnits { mass: "kg".into(), stiffness: "N/m".into(), damping: "N*s/m".into() };
    /// let b = ShearBuildingConfig { first_floor: 1, units, stories: vec![row; 4], damping_scale: vec![] };
    /// let top = b.rows(2..4);
    /// assert_eq!((top.first_floor, top.stories.len()), (3, 2));
    /// ```
    #[must_use]
    pub fn rows(&self, range: std::ops::Range<usize>) -> Self {
        Self {
            first_floor: self.first_floor.saturating_add(i64::try_from(range.start).unwrap_or(i64::MAX)),
            units: self.units.clone(),
            stories: self.stories[range.clone()].to_vec(),
            damping_scale: if self.damping_scale.is_empty() {
                Vec::new()
            } else {
                self.damping_scale[range].to_vec()
            },
        }
    }
}

impl QuarterCarConfig {
    fn assemble(
        &self,
        v: &Validator,
        name: String,
        description: String,
    ) -> Result<Structure, StructureError> {
        let ms = v.positive("model.sprung_mass_kg", self.sprung_mass_kg)?;
        let mu = v.positive("model.unsprung_mass_kg", self.unsprung_mass_kg)?;
        let ks = v.positive("model.suspension_stiffness_n_per_m", self.suspension_stiffness_n_per_m)?;
        let cs = v.non_negative("model.suspension_damping_n_s_per_m", self.suspension_damping_n_s_per_m)?;
        let kt = v.positive("model.tire_stiffness_n_per_m", self.tire_stiffness_n_per_m)?;
        let ct = v.non_negative("model.tire_damping_n_s_per_m", self.tire_damping_n_s_per_m)?;
        let links = vec![
            Link {
                label: "suspension".into(),
                lower: Some(1),
                upper: 0,
                stiffness_n_per_m: ks,
                damping_n_s_per_m: cs,
            },
            Link {
                label: "tire".into(),
                lower: None,
                upper: 1,
                stiffness_n_per_m: kt,
                damping_n_s_per_m: ct,
            },
        ];
        Ok(Structure::from_links(
            name,
            description,
            vec!["sprung".into(), "unsprung".into()],
            &[ms, mu],
            links,
        ))
    }
}

impl MatricesConfig {
    fn assemble(
        &self,
        v: &Validator,
        name: String,
        description: String,
    ) -> Result<Structure, StructureError> {
        let n = self.mass_kg.len();
        if n == 0 {
            return Err(v.err("model.mass_kg", &"[]", "needs at least one DOF"));
        }
        let read = |field: &str, rows: &Vec<Vec<f64>>| -> Result<Mat<f64>, StructureError> {
            if rows.len() != n {
                return Err(v.err(field, &format!("{} rows", rows.len()), &format!("must have {n} rows")));
            }
            let mut m = Mat::zeros(n, n);
            for (i, row) in rows.iter().enumerate() {
                if row.len() != n {
                    return Err(v.err(
                        &format!("{field}[{i}]"),
                        &format!("{} entries", row.len()),
                        &format!("must have {n} entries"),
                    ));
                }
                for (j, &x) in row.iter().enumerate() {
                    m[(i, j)] = v.finite(&format!("{field}[{i}][{j}]"), x)?;
                }
            }
            for i in 0..n {
                for j in 0..i {
                    let (a, b) = (m[(i, j)], m[(j, i)]);
                    if (a - b).abs() > 1e-12 * (a.abs() + b.abs()) {
                        return Err(v.err(
                            &format!("{field}[{i}][{j}]"),
                            &a,
                            &format!("must equal [{j}][{i}] = {b}"),
                        ));
                    }
                }
            }
            Ok(m)
        };
        let mass = read("model.mass_kg", &self.mass_kg)?;
        let damping = read("model.damping_n_s_per_m", &self.damping_n_s_per_m)?;
        let stiffness = read("model.stiffness_n_per_m", &self.stiffness_n_per_m)?;
        if mass.llt(faer::Side::Lower).is_err() {
            return Err(v.err("model.mass_kg", &"matrix", "must be positive definite"));
        }
        for (field, m) in [("model.damping_n_s_per_m", &damping), ("model.stiffness_n_per_m", &stiffness)] {
            let eig =
                m.self_adjoint_eigenvalues(faer::Side::Lower).map_err(|e| StructureError::Numerical {
                    structure: name.clone(),
                    operation: "eigenvalues",
                    reason: format!("{e:?}"),
                })?;
            let scale = eig.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
            if let Some(&lo) = eig.iter().find(|&&e| e < -1e-10 * scale) {
                return Err(v.err(field, &format!("eigenvalue {lo:e}"), "must be positive semi-definite"));
            }
        }
        let dof_labels = if self.dof_labels.is_empty() {
            (1..=n).map(|i| i.to_string()).collect()
        } else if self.dof_labels.len() == n {
            self.dof_labels.clone()
        } else {
            return Err(v.err(
                "model.dof_labels",
                &format!("{} labels", self.dof_labels.len()),
                &format!("must be empty or have {n} labels"),
            ));
        };
        let influence = if self.influence.is_empty() {
            vec![1.0; n]
        } else if self.influence.len() == n {
            for (i, &x) in self.influence.iter().enumerate() {
                v.finite(&format!("model.influence[{i}]"), x)?;
            }
            self.influence.clone()
        } else {
            return Err(v.err(
                "model.influence",
                &format!("{} entries", self.influence.len()),
                &format!("must be empty or have {n} entries"),
            ));
        };
        let mut links = Vec::with_capacity(self.links.len());
        for (i, l) in self.links.iter().enumerate() {
            if l.upper >= n {
                return Err(v.err(&format!("model.links[{i}].upper"), &l.upper, &format!("must be < {n}")));
            }
            if let Some(lo) = l.lower
                && (lo >= n || lo == l.upper)
            {
                return Err(v.err(
                    &format!("model.links[{i}].lower"),
                    &lo,
                    &format!("must be < {n} and differ from upper"),
                ));
            }
            let k = v.positive(&format!("model.links[{i}].stiffness_n_per_m"), l.stiffness_n_per_m)?;
            links.push(Link {
                label: l.label.clone(),
                lower: l.lower,
                upper: l.upper,
                stiffness_n_per_m: k,
                damping_n_s_per_m: 0.0,
            });
        }
        Ok(Structure { name, description, dof_labels, mass, damping, stiffness, influence, links })
    }
}

impl Structure {
    /// A chain (shear building) from floor masses and `(label, k, c)` of the story under each.
    fn chain(
        name: String,
        description: String,
        labels: &[String],
        masses: &[f64],
        stories: &[(String, f64, f64)],
    ) -> Self {
        let links = stories
            .iter()
            .enumerate()
            .map(|(i, (label, k, c))| Link {
                label: label.clone(),
                lower: i.checked_sub(1),
                upper: i,
                stiffness_n_per_m: *k,
                damping_n_s_per_m: *c,
            })
            .collect();
        Self::from_links(name, description, labels.to_vec(), masses, links)
    }

    /// Assembles diagonal `M` and `C`, `K` from link springs and dashpots; influence all ones.
    fn from_links(
        name: String,
        description: String,
        dof_labels: Vec<String>,
        masses: &[f64],
        links: Vec<Link>,
    ) -> Self {
        let n = masses.len();
        let mass = Mat::from_fn(n, n, |i, j| if i == j { masses[i] } else { 0.0 });
        let mut damping = Mat::zeros(n, n);
        let mut stiffness = Mat::zeros(n, n);
        for l in &links {
            add_link(&mut stiffness, l, l.stiffness_n_per_m);
            add_link(&mut damping, l, l.damping_n_s_per_m);
        }
        Self { name, description, dof_labels, mass, damping, stiffness, influence: vec![1.0; n], links }
    }

    /// Loads a fixture by name (a file `NAME.ron` in [`fixtures_dir`]) or by path (anything
    /// containing a path separator or ending in `.ron`).
    ///
    /// ```
    /// let s = rild_structures::Structure::load("base-isolated-5story").unwrap();
    /// assert_eq!(s.dof_count(), 6);
    /// ```
    pub fn load(name_or_path: &str) -> Result<Self, StructureError> {
        let path = resolve_fixture(name_or_path)?;
        StructureFile::read(&path)?.build(&path)
    }

    /// Validates and assembles a config built in code (errors say `<memory>`).
    ///
    /// ```
    /// use rild_structures::{ModelConfig, SdofConfig, SdofDamping, SdofStiffness, Structure, StructureFile};
    /// let file = StructureFile {
    ///     name: "sdof".into(),
    ///     description: "test".into(),
    ///     model: ModelConfig::Sdof(SdofConfig {
    ///         mass_kg: 1.0,
    ///         stiffness: SdofStiffness::NPerM(4.0),
    ///         damping: SdofDamping::RatioOfCritical(0.05),
    ///     }),
    /// };
    /// let s = Structure::from_file(&file).unwrap();
    /// assert!((s.damping()[(0, 0)] - 0.2).abs() < 1e-12);
    /// ```
    pub fn from_file(file: &StructureFile) -> Result<Self, StructureError> {
        file.build(Path::new(MEMORY))
    }

    /// Fixture name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Fixture description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Number of degrees of freedom `n`.
    pub fn dof_count(&self) -> usize {
        self.dof_labels.len()
    }

    /// DOF (floor) labels as printed in the fixture.
    pub fn dof_labels(&self) -> &[String] {
        &self.dof_labels
    }

    /// Mass matrix `M` (kg).
    pub fn mass(&self) -> &Mat<f64> {
        &self.mass
    }

    /// Damping matrix `C` (N·s/m).
    pub fn damping(&self) -> &Mat<f64> {
        &self.damping
    }

    /// Stiffness matrix `K` (N/m).
    pub fn stiffness(&self) -> &Mat<f64> {
        &self.stiffness
    }

    /// Influence vector `ι` of the ground acceleration (dimensionless).
    pub fn influence(&self) -> &[f64] {
        &self.influence
    }

    /// Links (stories) across which devices can act.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Index of the link labelled `label`.
    pub fn link_index(&self, label: &str) -> Result<usize, StructureError> {
        self.links.iter().position(|l| l.label == label).ok_or_else(|| StructureError::UnknownLabel {
            structure: self.name.clone(),
            what: "story",
            label: label.to_string(),
            available: self.links.iter().map(|l| l.label.as_str()).collect::<Vec<_>>().join(", "),
        })
    }

    /// Index of the DOF labelled `label`.
    pub fn dof_index(&self, label: &str) -> Result<usize, StructureError> {
        self.dof_labels.iter().position(|l| l == label).ok_or_else(|| StructureError::UnknownLabel {
            structure: self.name.clone(),
            what: "floor",
            label: label.to_string(),
            available: self.dof_labels.join(", "),
        })
    }

    /// Pattern vector `b` of link `link` (`+1` at its upper DOF, `−1` at its lower DOF).
    pub fn link_pattern(&self, link: usize) -> Vec<f64> {
        let mut b = vec![0.0; self.dof_count()];
        let l = &self.links[link];
        b[l.upper] = 1.0;
        if let Some(lo) = l.lower {
            b[lo] = -1.0;
        }
        b
    }

    /// RILD matrix `E` of a device of loss factor `eta` across link `link` (theory.md §4):
    /// `ηk` added exactly as a spring of that stiffness would be added to `K`.
    pub fn rild_matrix(&self, link: usize, eta: f64) -> Mat<f64> {
        let mut e = Mat::zeros(self.dof_count(), self.dof_count());
        let l = &self.links[link];
        add_link(&mut e, l, eta * l.stiffness_n_per_m);
        e
    }

    /// Total mass (kg) seen by the ground acceleration, `ιᵀ M ι`.
    pub fn total_mass_kg(&self) -> f64 {
        let n = self.dof_count();
        (0..n)
            .map(|i| (0..n).map(|j| self.influence[i] * self.mass[(i, j)] * self.influence[j]).sum::<f64>())
            .sum()
    }
}

/// Adds `value · b bᵀ` of link `l` to `m`.
pub(crate) fn add_link(m: &mut Mat<f64>, l: &Link, value: f64) {
    m[(l.upper, l.upper)] += value;
    if let Some(lo) = l.lower {
        m[(lo, lo)] += value;
        m[(lo, l.upper)] -= value;
        m[(l.upper, lo)] -= value;
    }
}

/// Directory holding the shipped fixtures (`fixtures/` at the workspace root), overridable
/// with the environment variable `RILD_FIXTURES`.
pub fn fixtures_dir() -> PathBuf {
    std::env::var_os("RILD_FIXTURES")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures"), PathBuf::from)
}

/// Names of the structure fixtures shipped in [`fixtures_dir`]`/structures`, sorted.
pub fn structure_names() -> Vec<String> {
    list_names(&fixtures_dir().join("structures"), "ron")
}

pub(crate) fn list_names(dir: &Path, ext: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)))
                .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

fn resolve_fixture(name_or_path: &str) -> Result<PathBuf, StructureError> {
    if name_or_path.contains(std::path::MAIN_SEPARATOR)
        || name_or_path.contains('/')
        || Path::new(name_or_path).extension().is_some_and(|e| e.eq_ignore_ascii_case("ron"))
    {
        return Ok(PathBuf::from(name_or_path));
    }
    let path = fixtures_dir().join("structures").join(format!("{name_or_path}.ron"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(StructureError::UnknownName {
            name: name_or_path.to_string(),
            available: structure_names().join(", "),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Structure, StructureError> {
        let p = Path::new("test.ron");
        StructureFile::from_ron(text, p)?.build(p)
    }

    const BUILDING: &str = r#"(name: "t", description: "d", model: ShearBuilding((
        first_floor: 0,
        units: (mass: "1e3 kg", stiffness: "kN/m", damping: "kN*s/m"),
        stories: [(mass: 2, stiffness: 3, damping: 0.5), (mass: 1, stiffness: 4, damping: 1)],
    )))"#;

    #[test]
    fn shear_building_assembles_in_si_units() {
        let s = parse(BUILDING).unwrap();
        assert_eq!(s.dof_labels(), ["0", "1"]);
        assert_eq!(s.mass()[(0, 0)], 2000.0);
        assert_eq!(s.stiffness()[(0, 0)], 7000.0);
        assert_eq!(s.stiffness()[(0, 1)], -4000.0);
        assert_eq!(s.stiffness()[(1, 1)], 4000.0);
        assert_eq!(s.damping()[(0, 0)], 1500.0);
        let e = s.rild_matrix(s.link_index("1").unwrap(), 0.5);
        assert_eq!((e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]), (2000.0, -2000.0, -2000.0, 2000.0));
        let e0 = s.rild_matrix(0, 0.5);
        assert_eq!((e0[(0, 0)], e0[(1, 1)]), (1500.0, 0.0));
    }

    fn check_invalid(text: &str, field: &str, value: &str) {
        match parse(text) {
            Err(StructureError::Invalid { file, field: f, value: v, .. }) => {
                assert_eq!(file, Path::new("test.ron"));
                assert_eq!(f, field);
                assert_eq!(v, value);
            }
            other => panic!("expected Invalid for {field}, got {other:?}"),
        }
    }

    #[test]
    fn errors_name_file_field_and_value() {
        check_invalid(
            &BUILDING.replace("stiffness: 4,", "stiffness: -4,"),
            "model.stories[1].stiffness",
            "-4",
        );
        check_invalid(&BUILDING.replace("mass: 2,", "mass: 0,"), "model.stories[0].mass", "0");
        check_invalid(&BUILDING.replace("damping: 0.5", "damping: -0.5"), "model.stories[0].damping", "-0.5");
        check_invalid(&BUILDING.replace("\"kN/m\"", "\"kN/mm\""), "model.units.stiffness", "\"kN/mm\"");
        check_invalid(
            &BUILDING.replace("first_floor: 0,", "damping_scale: [1],"),
            "model.damping_scale",
            "1 entries",
        );
        check_invalid(&BUILDING.replace("mass: 2,", "mass: inf,"), "model.stories[0].mass", "inf");
    }

    #[test]
    fn matrices_are_checked_for_shape_symmetry_and_definiteness() {
        let ok = r#"(name: "m", description: "d", model: Matrices((
            mass_kg: [[1, 0], [0, 1]], damping_n_s_per_m: [[0, 0], [0, 0]],
            stiffness_n_per_m: [[2, -1], [-1, 1]],
            links: [(label: "a", lower: None, upper: 0, stiffness_n_per_m: 1)],
        )))"#;
        assert_eq!(parse(ok).unwrap().dof_count(), 2);
        check_invalid(
            &ok.replace("[[2, -1], [-1, 1]]", "[[2, -1], [-1.5, 1]]"),
            "model.stiffness_n_per_m[1][0]",
            "-1.5",
        );
        check_invalid(
            &ok.replace("[[2, -1], [-1, 1]]", "[[2, -1], [-1]]"),
            "model.stiffness_n_per_m[1]",
            "1 entries",
        );
        check_invalid(&ok.replace("[[1, 0], [0, 1]]", "[[1, 0], [0, -1]]"), "model.mass_kg", "matrix");
        check_invalid(
            &ok.replace("[[2, -1], [-1, 1]]", "[[-2, 0], [0, 1]]"),
            "model.stiffness_n_per_m",
            "eigenvalue -2e0",
        );
        check_invalid(&ok.replace("upper: 0", "upper: 2"), "model.links[0].upper", "2");
    }

    #[test]
    fn parse_errors_and_unknown_names_are_reported() {
        assert!(matches!(parse("(name: 1)"), Err(StructureError::Parse { .. })));
        let e = Structure::load("no-such-building").unwrap_err().to_string();
        assert!(e.contains("no-such-building") && e.contains("base-isolated-5story"), "{e}");
    }

    #[test]
    fn every_shipped_fixture_loads() {
        let names = structure_names();
        assert!(names.len() >= 7, "{names:?}");
        for name in names {
            let s = Structure::load(&name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(s.name(), name, "fixture name field must match the file name");
        }
    }

    #[test]
    fn model_e_units_are_converted_on_load() {
        let s = Structure::load("inter-story-isolated-14story").unwrap();
        assert_eq!(s.dof_count(), 15);
        assert!((s.mass()[(0, 0)] - 5435e3).abs() < 1e-6);
        assert!((s.links()[9].stiffness_n_per_m - 0.530e8).abs() < 1e-3);
        assert!((s.links()[9].damping_n_s_per_m - 30.4e5).abs() < 1e-6);
    }
}
