//! A row of the field table and what it does: check a value against its ranges or choices
//! (the row's text is the message's allowed part) and say what it allows, as the
//! documentation shows it.

use std::cmp::Ordering;
use std::fmt::Display;

use crate::error::SimError;

/// One end of a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Open(f64),
    Closed(f64),
    Unbounded,
}

/// A plain range and what the error message says it must be when a value is outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: Bound,
    pub hi: Bound,
    /// The range bounds the magnitude (a signed radius).
    pub magnitude: bool,
    /// The message's "must be ..." part.
    pub says: &'static str,
}

/// What a field may hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// Every value within all of these ranges, checked in this order (finite for floats).
    Ranges(&'static [Range]),
    /// One of these names. The core's parser decides (it may take aliases); the message
    /// lists these.
    Choice(&'static [&'static str]),
    /// A rule of the other fields or of the presets, checked in code as documented here.
    Rule(&'static str),
    /// Any value of the field's type (a switch).
    Any,
}

/// A row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Dotted path; `<surface>` stands for `running`, `guide` or `stabilizing`, `[]` for
    /// every item of a list.
    pub path: &'static str,
    /// SI unit (`km/h` and `%` where the name says so); empty for names and counts.
    pub unit: &'static str,
    pub allowed: Allowed,
    /// Conditions on other fields, checked in code (documentation only).
    pub also: &'static str,
    /// What the field means, in one line.
    pub doc: &'static str,
    /// The default as documented when the default scenario's value does not say it (an
    /// absent field, or one that depends on the surface).
    pub default: &'static str,
}

pub(super) const fn closed(lo: f64, hi: f64, says: &'static str) -> Range {
    Range {
        lo: Bound::Closed(lo),
        hi: Bound::Closed(hi),
        magnitude: false,
        says,
    }
}

pub(super) const fn above(lo: Bound, says: &'static str) -> Range {
    Range {
        lo,
        hi: Bound::Unbounded,
        magnitude: false,
        says,
    }
}

pub(super) const fn field(
    path: &'static str,
    unit: &'static str,
    allowed: Allowed,
    doc: &'static str,
) -> Field {
    Field {
        path,
        unit,
        allowed,
        also: "",
        doc,
        default: "",
    }
}

impl Field {
    pub(super) const fn also(self, also: &'static str) -> Self {
        Self { also, ..self }
    }

    pub(super) const fn default(self, default: &'static str) -> Self {
        Self { default, ..self }
    }
}

/// A value a range can bound: compared exactly (an integer against an integral bound such
/// as 2^63 is not rounded to a float first).
pub(crate) trait Scalar: Copy + Display {
    fn within(self, range: &Range) -> bool;
}

fn admits(lo: Bound, hi: Bound, cmp: impl Fn(f64) -> Option<Ordering>) -> bool {
    let lo_ok = match lo {
        Bound::Open(b) => cmp(b) == Some(Ordering::Greater),
        Bound::Closed(b) => matches!(cmp(b), Some(Ordering::Greater | Ordering::Equal)),
        Bound::Unbounded => true,
    };
    let hi_ok = match hi {
        Bound::Open(b) => cmp(b) == Some(Ordering::Less),
        Bound::Closed(b) => matches!(cmp(b), Some(Ordering::Less | Ordering::Equal)),
        Bound::Unbounded => true,
    };
    lo_ok && hi_ok
}

impl Scalar for f64 {
    fn within(self, range: &Range) -> bool {
        let x = if range.magnitude { self.abs() } else { self };
        x.is_finite() && admits(range.lo, range.hi, |b| x.partial_cmp(&b))
    }
}

impl Scalar for u64 {
    fn within(self, range: &Range) -> bool {
        // Exact: the bound's integer part is exact as a u64 below 2^64.
        let cmp = |b: f64| {
            Some(if b < 0.0 {
                Ordering::Greater
            } else if b >= 18_446_744_073_709_551_616.0 {
                Ordering::Less
            } else {
                let whole = b.floor();
                match self.cmp(&(whole as u64)) {
                    Ordering::Equal if b > whole => Ordering::Less,
                    other => other,
                }
            })
        };
        admits(range.lo, range.hi, cmp)
    }
}

impl Scalar for usize {
    fn within(self, range: &Range) -> bool {
        (self as u64).within(range)
    }
}

impl Range {
    /// `Ok` when `v` is within, else the error naming `path`.
    pub(crate) fn check(&self, path: &str, v: impl Scalar) -> Result<(), SimError> {
        if v.within(self) {
            Ok(())
        } else {
            Err(SimError::invalid(path, self.says, v))
        }
    }
}

impl Field {
    /// The field's ranges (none for a choice or a rule).
    pub(crate) fn ranges(&self) -> &'static [Range] {
        match self.allowed {
            Allowed::Ranges(r) => r,
            _ => &[],
        }
    }

    /// Every range of the field, in order, on `v`.
    pub(crate) fn check(&self, v: impl Scalar) -> Result<(), SimError> {
        self.check_at(self.path, v)
    }

    /// [`Field::check`] on the field at `path` (a surface's or a list item's, [`Field::at`]).
    pub(crate) fn check_at(&self, path: &str, v: impl Scalar) -> Result<(), SimError> {
        self.ranges().iter().try_for_each(|r| r.check(path, v))
    }

    /// The path of the field of `surface` (for `<surface>`) and of item `index` (for the
    /// first `[]`).
    pub(crate) fn at(&self, surface: &str, index: usize) -> String {
        self.path
            .replace("<surface>", surface)
            .replacen("[]", &format!("[{index}]"), 1)
    }

    /// `got` parsed by the core's `parse`; its error names the field and this row's choices.
    pub(crate) fn choose<T, E>(
        &self,
        got: &str,
        parse: impl FnOnce(&str) -> Result<T, E>,
    ) -> Result<T, SimError> {
        self.choose_at(self.path, got, parse)
    }

    /// [`Field::choose`] for the field at `path`.
    pub(crate) fn choose_at<T, E>(
        &self,
        path: &str,
        got: &str,
        parse: impl FnOnce(&str) -> Result<T, E>,
    ) -> Result<T, SimError> {
        parse(got).map_err(|_| SimError::invalid(path, &self.says(), format!("{got:?}")))
    }

    /// The message's "must be ..." for a choice: `one of "a", "b"`.
    fn says(&self) -> String {
        format!("one of {}", choices(self.choices()))
    }

    /// The names of a choice (none for other fields).
    pub fn choices(&self) -> &'static [&'static str] {
        match self.allowed {
            Allowed::Choice(names) => names,
            _ => &[],
        }
    }

    /// What the field may hold as the documentation says it: the ranges' intersection, the
    /// choices or the rule, then the conditions on other fields.
    pub fn allowed_text(&self) -> String {
        let main = match self.allowed {
            Allowed::Ranges(r) => intersection(r),
            Allowed::Choice(names) => choices(names),
            Allowed::Rule(text) => text.to_owned(),
            Allowed::Any => String::new(),
        };
        match (main.is_empty(), self.also.is_empty()) {
            (_, true) => main,
            (true, false) => self.also.to_owned(),
            (false, false) => format!("{main}; {}", self.also),
        }
    }

    /// The section the field is in (`train`, ..., `irregularity.<surface>` for a surface's).
    pub fn section(&self) -> &'static str {
        let name = self.name();
        &self.path[..self.path.len() - name.len() - 1]
    }

    /// The field's name within its section (`speed_kmh`, `elements[].radius`).
    pub fn name(&self) -> &'static str {
        let head = if self.path.starts_with("irregularity.<surface>.") {
            "irregularity.<surface>.".len()
        } else {
            self.path.find('.').map_or(0, |i| i + 1)
        };
        &self.path[head..]
    }
}

/// Names quoted and listed: `"a", "b"`.
fn choices(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A number as the documentation writes it: 2^63, 1e5, 0.01.
fn shown(x: f64) -> String {
    if x == 9_223_372_036_854_775_808.0 {
        "2^63".into()
    } else if x != 0.0 && (x.abs() >= 1e4 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The tightest of every range's bounds, as `[a, b]`, `(a, b]`, `>= a` or `<= b`.
fn intersection(ranges: &[Range]) -> String {
    let value = |b: Bound| match b {
        Bound::Open(x) | Bound::Closed(x) => Some(x),
        Bound::Unbounded => None,
    };
    // The tighter of two bounds of one side; `above`: the side is the lower one.
    let tighter = |a: Bound, b: Bound, lower: bool| match (value(a), value(b)) {
        (None, _) => b,
        (_, None) => a,
        (Some(x), Some(y)) if x == y => {
            if matches!(a, Bound::Open(_)) {
                a
            } else {
                b
            }
        }
        (Some(x), Some(y)) => {
            if (x > y) == lower {
                a
            } else {
                b
            }
        }
    };
    let (mut lo, mut hi) = (Bound::Unbounded, Bound::Unbounded);
    for r in ranges {
        lo = tighter(lo, r.lo, true);
        hi = tighter(hi, r.hi, false);
    }
    let magnitude = ranges.iter().any(|r| r.magnitude);
    let text = match (lo, hi) {
        (Bound::Unbounded, Bound::Unbounded) => String::new(),
        (Bound::Unbounded, Bound::Open(b)) => format!("< {}", shown(b)),
        (Bound::Unbounded, Bound::Closed(b)) => format!("<= {}", shown(b)),
        (Bound::Open(a), Bound::Unbounded) => format!("> {}", shown(a)),
        (Bound::Closed(a), Bound::Unbounded) => format!(">= {}", shown(a)),
        (Bound::Open(a) | Bound::Closed(a), Bound::Open(b) | Bound::Closed(b)) => {
            let open = if matches!(lo, Bound::Open(_)) {
                '('
            } else {
                '['
            };
            let close = if matches!(hi, Bound::Open(_)) {
                ')'
            } else {
                ']'
            };
            format!("{open}{}, {}{close}", shown(a), shown(b))
        }
    };
    if magnitude {
        format!("magnitude in {text}")
    } else {
        text
    }
}

impl Field {
    /// The default as the documentation shows it: the default scenario's value (the running
    /// surface's for a surface field), or [`Field::default`]'s text.
    pub fn default_text(&self) -> String {
        if !self.default.is_empty() {
            return self.default.to_owned();
        }
        let doc = serde_json::to_value(super::Scenario::default()).unwrap_or_default();
        let value = self
            .path
            .replace("<surface>", "running")
            .split('.')
            .try_fold(&doc, |v, key| v.get(key));
        match value {
            Some(serde_json::Value::Null) | None => String::new(),
            Some(v) => format!("`{v}`"),
        }
    }
}
