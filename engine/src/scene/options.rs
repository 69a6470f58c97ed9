//! Reading the option maps of scene calls (`#{ mass: 1.0, com: [0, 0, 0] }`) with errors that say
//! which key is wrong and what was expected. Unknown keys are errors, so typos never pass silently.

use glam::DVec3;
use rhai::{Dynamic, Map};

/// A typed view of one option map, for the call named `call`.
pub struct Options<'a> {
    call: &'a str,
    map: Map,
}

impl<'a> Options<'a> {
    /// Wraps `map`; fails when it has a key outside `allowed`.
    pub fn new(call: &'a str, map: Map, allowed: &[&str]) -> Result<Options<'a>, String> {
        if let Some(k) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(format!(
                "{call}: unknown option '{k}' (allowed: {})",
                allowed.join(", ")
            ));
        }
        Ok(Options { call, map })
    }

    /// True when the key is present.
    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// A finite number (integer or float) or `default` when absent; NaN and infinities (which a
    /// script can compute, e.g. `0.0 / 0.0`) are refused.
    pub fn number_or(&self, key: &str, default: f64) -> Result<f64, String> {
        match self.map.get(key) {
            None => Ok(default),
            Some(v) => number(v).ok_or_else(|| match v.as_float() {
                Ok(x) => format!("{}: option '{key}' is {x}, not a finite number", self.call),
                Err(_) => format!(
                    "{}: option '{key}' must be a number, got {}",
                    self.call,
                    v.type_name()
                ),
            }),
        }
    }

    /// A required number.
    pub fn number(&self, key: &str) -> Result<f64, String> {
        if !self.has(key) {
            return Err(format!("{}: option '{key}' is required", self.call));
        }
        self.number_or(key, 0.0)
    }

    /// An array of numbers of length `n`, or `None` when absent.
    pub fn numbers(&self, key: &str, n: Option<usize>) -> Result<Option<Vec<f64>>, String> {
        let Some(v) = self.map.get(key) else {
            return Ok(None);
        };
        numbers(v, n)
            .map(Some)
            .map_err(|e| format!("{}: option '{key}' {e}", self.call))
    }

    /// A 3-vector `[x, y, z]` or `default` when absent.
    pub fn vec3_or(&self, key: &str, default: DVec3) -> Result<DVec3, String> {
        Ok(self
            .numbers(key, Some(3))?
            .map(|v| DVec3::new(v[0], v[1], v[2]))
            .unwrap_or(default))
    }

    /// A boolean or `default` when absent.
    pub fn bool_or(&self, key: &str, default: bool) -> Result<bool, String> {
        match self.map.get(key) {
            None => Ok(default),
            Some(v) => v.as_bool().map_err(|t| {
                format!(
                    "{}: option '{key}' must be true or false, got {t}",
                    self.call
                )
            }),
        }
    }

    /// The raw value of a key, if present.
    pub fn raw(&self, key: &str) -> Option<&Dynamic> {
        self.map.get(key)
    }

    /// A string or `None` when absent.
    pub fn string(&self, key: &str) -> Result<Option<String>, String> {
        match self.map.get(key) {
            None => Ok(None),
            Some(v) => v
                .clone()
                .into_string()
                .map(Some)
                .map_err(|t| format!("{}: option '{key}' must be a string, got {t}", self.call)),
        }
    }

    /// A list of strings or `None` when absent.
    pub fn string_list(&self, key: &str) -> Result<Option<Vec<String>>, String> {
        let Some(v) = self.map.get(key) else {
            return Ok(None);
        };
        let arr = v
            .clone()
            .try_cast::<rhai::Array>()
            .ok_or_else(|| format!("{}: option '{key}' must be a list of strings", self.call))?;
        arr.into_iter()
            .map(|d| {
                d.into_string().map_err(|t| {
                    format!(
                        "{}: every entry of '{key}' must be a string, got {t}",
                        self.call
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// A nested map or `None` when absent.
    pub fn map(&self, key: &str) -> Result<Option<Map>, String> {
        match self.map.get(key) {
            None => Ok(None),
            Some(v) => v
                .clone()
                .try_cast::<Map>()
                .map(Some)
                .ok_or_else(|| format!("{}: option '{key}' must be a map #{{ … }}", self.call)),
        }
    }

    /// A list of maps or `None` when absent.
    pub fn maps(&self, key: &str) -> Result<Option<Vec<Map>>, String> {
        let Some(v) = self.map.get(key) else {
            return Ok(None);
        };
        let arr = v
            .clone()
            .try_cast::<rhai::Array>()
            .ok_or_else(|| format!("{}: option '{key}' must be a list [ … ]", self.call))?;
        arr.into_iter()
            .map(|d| {
                d.try_cast::<Map>().ok_or_else(|| {
                    format!(
                        "{}: every entry of '{key}' must be a map #{{ … }}",
                        self.call
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }
}

/// A finite number from an integer or float value; `None` for other values and for NaN and
/// infinities, so that no scene verb can take a non-finite number in.
pub fn number(v: &Dynamic) -> Option<f64> {
    if let Ok(f) = v.as_float() {
        f.is_finite().then_some(f)
    } else {
        v.as_int().ok().map(|i| i as f64)
    }
}

/// An array of finite numbers, optionally of a fixed length (NaN and infinities are refused).
pub fn numbers(v: &Dynamic, n: Option<usize>) -> Result<Vec<f64>, String> {
    let arr = v
        .clone()
        .try_cast::<rhai::Array>()
        .ok_or("must be a list of numbers")?;
    if let Some(n) = n
        && arr.len() != n
    {
        return Err(format!("must have {n} numbers, got {}", arr.len()));
    }
    arr.iter()
        .enumerate()
        .map(|(k, d)| {
            number(d).ok_or_else(|| match d.as_float() {
                Ok(x) => format!("must hold finite numbers only: element {k} is {x}"),
                Err(_) => "must contain only numbers".to_string(),
            })
        })
        .collect()
}
