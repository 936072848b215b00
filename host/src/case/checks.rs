//! Checks shared by the sections' validation: numbers, vectors, tables, names and body
//! references, and a serde helper for a number-or-word value.

use super::{Case, GROUND};
use std::collections::{HashMap, HashSet};

/// A TOML value that is a number (→ `number(v)`) or the one string `word` (→ `named`), with
/// `expecting` the message for anything else.
pub(crate) fn number_or_word<'de, D: serde::Deserializer<'de>, T>(
    d: D,
    expecting: &'static str,
    word: &'static str,
    number: fn(f64) -> T,
    named: T,
) -> Result<T, D::Error> {
    struct V<T> {
        expecting: &'static str,
        word: &'static str,
        number: fn(f64) -> T,
        named: T,
    }
    impl<T> serde::de::Visitor<'_> for V<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(self.expecting)
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<T, E> {
            Ok((self.number)(v))
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
            if v == self.word {
                Ok(self.named)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
            }
        }
    }
    d.deserialize_any(V {
        expecting,
        word,
        number,
        named,
    })
}

/// "[x, y, z]" of a 3-vector, for messages.
pub(super) fn fmt3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

/// Whether every value is finite.
pub(super) fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Checks one value is finite and > 0; `what` is the section + key ("[simulation] dt").
pub(crate) fn positive(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {v}: must be a finite number > 0"))
    }
}

/// Checks one value is finite and ≥ 0; `what` is the section + key ("[waves] ramp").
pub(crate) fn non_negative(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {v}: must be a finite number ≥ 0"))
    }
}

/// Checks every component of a 3-vector is finite; `what` is the section + key.
pub(super) fn finite3(what: &str, v: &[f64; 3]) -> Result<(), String> {
    if all_finite(v) {
        Ok(())
    } else {
        Err(format!(
            "{what} = {}: every component must be finite",
            fmt3(v)
        ))
    }
}

/// A direction: finite and non-zero.
pub(super) fn axis3(what: &str, v: &[f64; 3]) -> Result<(), String> {
    finite3(what, v)?;
    if v.iter().map(|x| x * x).sum::<f64>().sqrt() == 0.0 {
        return Err(format!("{what} = {}: must be a non-zero vector", fmt3(v)));
    }
    Ok(())
}

/// Checks a table of [x, F] rows: not empty, finite, x strictly increasing.
pub(super) fn increasing_table(what: &str, rows: &[[f64; 2]]) -> Result<(), String> {
    if rows.is_empty() {
        return Err(format!("{what} is empty: give at least one [x, F] row"));
    }
    for (i, r) in rows.iter().enumerate() {
        if !all_finite(r) {
            return Err(format!(
                "{what} row {} = [{}, {}]: values must be finite",
                i + 1,
                r[0],
                r[1]
            ));
        }
        if i > 0 && r[0] <= rows[i - 1][0] {
            return Err(format!(
                "{what} row {} has x = {} after x = {}: the first column must be strictly \
                 increasing",
                i + 1,
                r[0],
                rows[i - 1][0]
            ));
        }
    }
    Ok(())
}

/// Names shared by bodies, joints and PTOs (they prefix output columns): each name with the
/// section that claimed it first, hashed so that validation stays linear in the number of
/// bodies (a farm of 10⁵ bodies is checked in milliseconds; a linear search made it quadratic).
#[derive(Default)]
pub(super) struct Names {
    /// Claim order, for [`Names::taken`].
    order: Vec<String>,
    /// Name → the section that claimed it.
    owners: HashMap<String, String>,
    /// The names claimed by `[[bodies]]` ([`Names::claim_body`]).
    bodies: HashSet<String>,
}

impl Names {
    /// Claims `name` for `owner` (its section, e.g. `[[joints]] #2 "hinge"`); a name already
    /// claimed is an error naming the first owner.
    pub(super) fn claim(&mut self, name: &str, owner: String) -> Result<(), String> {
        if let Some(first) = self.owners.get(name) {
            return Err(format!(
                "{owner}: name = \"{name}\" is already used by {first} (names must be unique)"
            ));
        }
        self.owners.insert(name.to_string(), owner);
        self.order.push(name.to_string());
        Ok(())
    }

    /// Claims a body's name ([`Names::claim`]) and records it as a body for [`body_pair`].
    pub(super) fn claim_body(&mut self, name: &str, owner: String) -> Result<(), String> {
        self.claim(name, owner)?;
        self.bodies.insert(name.to_string());
        Ok(())
    }

    /// The claimed names in claim order.
    pub(super) fn taken(&self) -> Vec<String> {
        self.order.clone()
    }
}

/// A body reference of a joint or PTO (`key` = body1 or body2): a body name or "ground".
fn body_ref(c: &Case, names: &Names, sec: &str, key: &str, name: &str) -> Result<(), String> {
    if name == GROUND || names.bodies.contains(name) {
        Ok(())
    } else {
        let known: Vec<&str> = c.bodies.iter().take(20).map(|b| b.name.as_str()).collect();
        let more = if c.bodies.len() > known.len() {
            format!(" and {} more", c.bodies.len() - known.len())
        } else {
            String::new()
        };
        Err(format!(
            "{sec}: {key} = \"{name}\" is not a body (known: {}{more}, or \"ground\")",
            known.join(", ")
        ))
    }
}

/// The body pair of a joint or PTO: both references valid, not both ground, not the same body.
pub(super) fn body_pair(
    c: &Case,
    names: &Names,
    sec: &str,
    b1: &str,
    b2: &str,
) -> Result<(), String> {
    body_ref(c, names, sec, "body1", b1)?;
    body_ref(c, names, sec, "body2", b2)?;
    if b1 == GROUND && b2 == GROUND {
        return Err(format!("{sec}: body1 and body2 are both \"ground\""));
    }
    if b1 == b2 {
        return Err(format!("{sec}: body1 and body2 are the same body \"{b1}\""));
    }
    Ok(())
}
