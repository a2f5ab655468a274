//! The integration scheme and its name in scenario files.

use core::fmt;
use core::str::FromStr;

/// Integration scheme. A scenario file names it (`integrator: "zoh"`): serde reads and writes
/// it as that string, and an unknown name is refused listing the known ones.
///
/// ```
/// use rild_structures::Scheme;
/// assert_eq!("rk4".parse::<Scheme>(), Ok(Scheme::Rk4));
/// assert_eq!(Scheme::Newmark.name(), "newmark");
/// let err = "rk5".parse::<Scheme>().unwrap_err().to_string();
/// assert_eq!(err, "unknown integrator `rk5`; choose from zoh, cr, rk4, newmark");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum Scheme {
    /// Exact zero-order-hold discretisation (matrix exponential).
    Zoh,
    /// Chen–Ricles explicit unconditionally stable algorithm.
    Cr,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// Newmark average acceleration.
    Newmark,
}

impl Scheme {
    /// Every scheme, in the order the error lists them.
    pub const ALL: [Self; 4] = [Self::Zoh, Self::Cr, Self::Rk4, Self::Newmark];

    /// The name in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Zoh => "zoh",
            Self::Cr => "cr",
            Self::Rk4 => "rk4",
            Self::Newmark => "newmark",
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no [`Scheme`]'s.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownScheme(pub String);

impl fmt::Display for UnknownScheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown integrator `{}`; choose from ", self.0)?;
        for (i, scheme) in Scheme::ALL.iter().enumerate() {
            write!(f, "{}{scheme}", if i == 0 { "" } else { ", " })?;
        }
        Ok(())
    }
}

impl std::error::Error for UnknownScheme {}

impl FromStr for Scheme {
    type Err = UnknownScheme;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|s| s.name() == name).ok_or_else(|| UnknownScheme(name.to_owned()))
    }
}

impl TryFrom<String> for Scheme {
    type Error = UnknownScheme;

    fn try_from(name: String) -> Result<Self, Self::Error> {
        name.parse()
    }
}

impl From<Scheme> for &'static str {
    fn from(scheme: Scheme) -> Self {
        scheme.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Scenario {
        integrator: Scheme,
    }

    #[test]
    fn a_scenario_holds_the_scheme_as_its_name() {
        for scheme in Scheme::ALL {
            let text = ron::to_string(&Scenario { integrator: scheme }).unwrap();
            assert_eq!(text, format!("(integrator:\"{}\")", scheme.name()));
            assert_eq!(ron::from_str::<Scenario>(&text).unwrap(), Scenario { integrator: scheme });
        }
    }

    #[test]
    fn an_unknown_name_is_refused_listing_every_scheme() {
        let err = ron::from_str::<Scenario>("(integrator: \"euler\")").unwrap_err().to_string();
        assert!(err.contains("unknown integrator `euler`; choose from zoh, cr, rk4, newmark"), "{err}");
        assert!(ron::from_str::<Scenario>("(integrator: Zoh)").is_err());
        for scheme in Scheme::ALL {
            assert!(UnknownScheme("x".into()).to_string().contains(scheme.name()));
        }
    }
}
