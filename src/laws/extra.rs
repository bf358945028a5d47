//! Laws a caller brings beyond the registry, run by name in a batch: a law written outside
//! this crate (the Python binding's `vs6d_sim.Law`), with the controller, plant, cameras,
//! recording, metrics and claims unchanged.

use super::{registry, Law};
use crate::error::{Error, Result};

/// Named law prototypes; each run gets a copy of its law ([`super::LawClone`]), goal unset.
#[derive(Clone, Default)]
pub struct ExtraLaws {
    laws: Vec<(String, Box<dyn Law>)>,
}

impl ExtraLaws {
    /// No extra laws.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add `law` under `name`: an error when the name is empty, a registered law's, or given
    /// twice.
    pub fn add(&mut self, name: &str, law: Box<dyn Law>) -> Result<()> {
        let problem = if name.trim().is_empty() {
            Some("the name is empty".to_string())
        } else if registry::entry(name).is_some() {
            Some(format!("{name:?} is a registered law (registered: {})", registry::known_list()))
        } else if self.contains(name) {
            Some(format!("{name:?} is given twice"))
        } else {
            None
        };
        if let Some(reason) = problem {
            return Err(Error::Config { what: "extra_laws".into(), field: name.into(), reason });
        }
        self.laws.push((name.to_string(), law));
        Ok(())
    }

    /// Whether a law is added as `name`.
    pub fn contains(&self, name: &str) -> bool {
        self.laws.iter().any(|(n, _)| n == name)
    }

    /// The added names, in the order added.
    pub fn names(&self) -> Vec<&str> {
        self.laws.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// A copy of the law added as `name`, or None.
    pub fn build(&self, name: &str) -> Option<Box<dyn Law>> {
        self.laws.iter().find(|(n, _)| n == name).map(|(_, l)| l.clone_law())
    }
}

impl std::fmt::Debug for ExtraLaws {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::registry::LawSettings;

    fn ibvs() -> Box<dyn Law> {
        registry::build("ibvs", &LawSettings::default()).expect("registered")
    }

    #[test]
    fn names_are_checked_and_kept_in_order() {
        let mut extra = ExtraLaws::new();
        extra.add("mine", ibvs()).unwrap();
        extra.add("other", ibvs()).unwrap();
        assert_eq!(extra.names(), ["mine", "other"]);
        for bad in ["", " ", "ibvs", "mine"] {
            let e = extra.add(bad, ibvs()).unwrap_err().to_string();
            assert!(e.starts_with("extra_laws: "), "{bad:?}: {e}");
        }
        assert_eq!(extra.build("other").map(|l| l.dim()), Some(16));
        assert!(extra.build("ibvs").is_none());
    }
}
