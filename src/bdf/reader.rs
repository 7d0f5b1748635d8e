//! Typed field readers: every card parser reads its fields through a [`CardReader`], so every
//! error names the file, line, card, field number and field name.

use super::error::{BdfError, FieldProblem, FileId, Location};
use super::field::{Value, classify, is_thru, parse_int, parse_real};
use super::issue::{Issue, Scope};
use super::lines::CardBuffer;

/// A DOF component list such as `123456` (bit k-1 set for component k).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct Components(pub u8);

impl Components {
    pub const ALL: Components = Components(0b11_1111);
    pub const NONE: Components = Components(0);

    /// Component `k` (1-6) is in the list.
    pub fn has(self, k: usize) -> bool {
        (1..=6).contains(&k) && self.0 & (1 << (k - 1)) != 0
    }
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// The components as 0-based DOF indices (0 = T1 ... 5 = R3).
    pub fn dofs(self) -> impl Iterator<Item = usize> {
        (0..6).filter(move |k| self.0 & (1 << k) != 0)
    }
    /// Parse `123456`-style text; `0` or blank gives the empty list.
    pub fn parse(text: &str) -> Option<Components> {
        let mut bits = 0u8;
        for c in text.bytes() {
            match c {
                b'0' if text.len() == 1 => {}
                b'1'..=b'6' => {
                    let b = 1 << (c - b'1');
                    if bits & b != 0 {
                        return None;
                    }
                    bits |= b;
                }
                _ => return None,
            }
        }
        Some(Components(bits))
    }
}

impl std::fmt::Display for Components {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0 == 0 {
            return write!(f, "0");
        }
        for k in 1..=6 {
            if self.has(k) {
                write!(f, "{k}")?;
            }
        }
        Ok(())
    }
}

/// An integer or a real in a field that accepts either (e.g. CBAR X1/G0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntOrReal {
    Int(i64),
    Real(f64),
}

/// Read access to the data fields of one card (1-based, pyNastran numbering).
pub struct CardReader<'a> {
    pub(crate) card: &'a CardBuffer,
    pub(crate) file: FileId,
}

impl<'a> CardReader<'a> {
    pub(crate) fn new(card: &'a CardBuffer, file: FileId) -> Self {
        CardReader { card, file }
    }

    /// The card name, upper case.
    pub fn name(&self) -> &str {
        &self.card.name
    }

    /// Location of the card's first line.
    pub fn location(&self) -> Location {
        Location {
            file: self.file,
            line: self.card.line,
        }
    }

    /// Number of data fields up to the last non-blank one.
    pub fn nfields(&self) -> usize {
        (1..=self.card.spans.len())
            .rev()
            .find(|&i| !self.card.field(i).is_empty())
            .unwrap_or(0)
    }

    /// Trimmed text of field `i` ("" when blank or past the end).
    #[inline(always)]
    pub fn text(&self, i: usize) -> &str {
        self.card.field(i)
    }

    /// A finding about field `i` that does not stop reading (see [`Issue`]).
    pub fn issue(&self, i: usize, name: &'static str, scope: Scope, msg: String) -> Issue {
        let (line, field) = self.field_position(i);
        Issue {
            loc: Some(Location {
                file: self.file,
                line,
            }),
            card: Some(self.card.name.clone()),
            field: Some((field, name)),
            scope,
            msg,
        }
    }

    /// Build a field error for field `i`.
    #[cold]
    pub fn error(&self, i: usize, name: &'static str, problem: FieldProblem) -> BdfError {
        let (line, field) = self.field_position(i);
        BdfError::Field {
            loc: Location {
                file: self.file,
                line,
            },
            card: self.card.name.clone(),
            field,
            name,
            problem,
        }
    }

    /// The line and the Nastran field number (on that line) of data field `i`.
    fn field_position(&self, i: usize) -> (u32, usize) {
        match self.card.spans.get(i.wrapping_sub(1)) {
            Some(s) => (s.line, s.column_field as usize),
            None => {
                // Past the end: name the card's last line and the Nastran field it would have.
                let last = self
                    .card
                    .spans
                    .last()
                    .map(|s| s.line)
                    .unwrap_or(self.card.line);
                (last, (i.saturating_sub(1)) % 8 + 2)
            }
        }
    }

    fn check_blanks(&self, i: usize, name: &'static str) -> Result<&str, BdfError> {
        let t = self.text(i);
        if t.len() > 1 && t.bytes().any(|c| c == b' ') {
            return Err(self.error(i, name, FieldProblem::EmbeddedBlank(t.to_string())));
        }
        Ok(t)
    }

    /// The problem with a field that did not parse as `kind`: an embedded blank, or `other`.
    fn bad_field(&self, i: usize, name: &'static str, t: &str, other: FieldProblem) -> BdfError {
        if t.bytes().any(|c| c == b' ') {
            return self.error(i, name, FieldProblem::EmbeddedBlank(t.to_string()));
        }
        self.error(i, name, other)
    }

    /// An optional integer.
    #[inline(always)]
    pub fn int_opt(&self, i: usize, name: &'static str) -> Result<Option<i64>, BdfError> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        match parse_int(t) {
            Some(v) => Ok(Some(v)),
            None => Err(self.not_an_int(i, name, t)),
        }
    }

    /// The error for field `i` holding `t`, which is not an integer (kept out of line: the
    /// readers' fast path stays small).
    #[cold]
    #[inline(never)]
    fn not_an_int(&self, i: usize, name: &'static str, t: &str) -> BdfError {
        let problem = match classify(t) {
            Some(Value::Real(_)) => FieldProblem::RealForInteger(t.to_string()),
            _ => FieldProblem::NotANumber(t.to_string()),
        };
        self.bad_field(i, name, t, problem)
    }

    /// A required integer.
    #[inline(always)]
    pub fn int(&self, i: usize, name: &'static str) -> Result<i64, BdfError> {
        self.int_opt(i, name)?
            .ok_or_else(|| self.error(i, name, FieldProblem::Missing))
    }

    /// An integer with a Nastran default for a blank field.
    #[inline(always)]
    pub fn int_or(&self, i: usize, name: &'static str, default: i64) -> Result<i64, BdfError> {
        Ok(self.int_opt(i, name)?.unwrap_or(default))
    }

    /// A required positive id (> 0), as u32.
    #[inline(always)]
    pub fn id(&self, i: usize, name: &'static str) -> Result<u32, BdfError> {
        let v = self.int(i, name)?;
        self.to_id(i, name, v)
    }

    /// An optional id; blank or 0 means "none".
    #[inline(always)]
    pub fn id_opt(&self, i: usize, name: &'static str) -> Result<Option<u32>, BdfError> {
        match self.int_opt(i, name)? {
            None | Some(0) => Ok(None),
            Some(v) => self.to_id(i, name, v).map(Some),
        }
    }

    #[inline(always)]
    fn to_id(&self, i: usize, name: &'static str, v: i64) -> Result<u32, BdfError> {
        if v <= 0 || v > u32::MAX as i64 {
            return Err(self.error(
                i,
                name,
                FieldProblem::Invalid(format!("id {v} must be a positive integer")),
            ));
        }
        Ok(v as u32)
    }

    /// An optional real.
    #[inline(always)]
    pub fn real_opt(&self, i: usize, name: &'static str) -> Result<Option<f64>, BdfError> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        match parse_real(t) {
            Some(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.not_a_real(i, name, t)),
        }
    }

    /// The error for field `i` holding `t`, which is not a finite real (out of line, as
    /// [`Self::not_an_int`]).
    #[cold]
    #[inline(never)]
    fn not_a_real(&self, i: usize, name: &'static str, t: &str) -> BdfError {
        if parse_real(t).is_some() {
            return self.error(
                i,
                name,
                FieldProblem::Invalid(format!("'{t}' overflows a double")),
            );
        }
        let problem = match classify(t) {
            Some(Value::Int(_)) => FieldProblem::IntegerForReal(t.to_string()),
            _ => FieldProblem::NotANumber(t.to_string()),
        };
        self.bad_field(i, name, t, problem)
    }

    /// A required real.
    #[inline(always)]
    pub fn real(&self, i: usize, name: &'static str) -> Result<f64, BdfError> {
        self.real_opt(i, name)?
            .ok_or_else(|| self.error(i, name, FieldProblem::Missing))
    }

    /// A real with a Nastran default for a blank field.
    #[inline(always)]
    pub fn real_or(&self, i: usize, name: &'static str, default: f64) -> Result<f64, BdfError> {
        Ok(self.real_opt(i, name)?.unwrap_or(default))
    }

    /// An integer or a real (blank gives `None`).
    pub fn int_or_real(&self, i: usize, name: &'static str) -> Result<Option<IntOrReal>, BdfError> {
        let t = self.check_blanks(i, name)?;
        if t.is_empty() {
            return Ok(None);
        }
        match classify(t) {
            Some(Value::Int(v)) => Ok(Some(IntOrReal::Int(v))),
            Some(Value::Real(v)) => Ok(Some(IntOrReal::Real(v))),
            _ => Err(self.error(i, name, FieldProblem::NotANumber(t.to_string()))),
        }
    }

    /// An optional string (upper case); a number here is an error.
    pub fn string_opt(&self, i: usize, name: &'static str) -> Result<Option<String>, BdfError> {
        let t = self.check_blanks(i, name)?;
        if t.is_empty() {
            return Ok(None);
        }
        if !t.as_bytes()[0].is_ascii_alphabetic() {
            return Err(self.error(i, name, FieldProblem::NumberForString(t.to_string())));
        }
        Ok(Some(t.to_ascii_uppercase()))
    }

    /// A required string (upper case).
    pub fn string(&self, i: usize, name: &'static str) -> Result<String, BdfError> {
        self.string_opt(i, name)?
            .ok_or_else(|| self.error(i, name, FieldProblem::Missing))
    }

    /// A component list (`123456`); blank gives `default`.
    pub fn components_or(
        &self,
        i: usize,
        name: &'static str,
        default: Components,
    ) -> Result<Components, BdfError> {
        let t = self.check_blanks(i, name)?;
        if t.is_empty() {
            return Ok(default);
        }
        Components::parse(t)
            .ok_or_else(|| self.error(i, name, FieldProblem::BadComponents(t.to_string())))
    }

    /// A required, non-empty component list.
    pub fn components(&self, i: usize, name: &'static str) -> Result<Components, BdfError> {
        let c = self.components_or(i, name, Components::NONE)?;
        if c.is_empty() {
            return Err(self.error(i, name, FieldProblem::Missing));
        }
        Ok(c)
    }

    /// A list of ids from field `from` to the last field, blanks skipped, with `A THRU B`
    /// ranges expanded.
    pub fn id_list(&self, from: usize, name: &'static str) -> Result<Vec<u32>, BdfError> {
        let n = self.nfields();
        let mut out = Vec::new();
        let mut i = from;
        while i <= n {
            let t = self.text(i);
            if t.is_empty() {
                i += 1;
                continue;
            }
            if is_thru(t) {
                let Some(&lo) = out.last() else {
                    return Err(self.error(
                        i,
                        name,
                        FieldProblem::Invalid("THRU without a first id".into()),
                    ));
                };
                let mut j = i + 1;
                while j <= n && self.text(j).is_empty() {
                    j += 1;
                }
                let hi = self.id(j, name)?;
                if hi < lo {
                    return Err(self.error(
                        j,
                        name,
                        FieldProblem::Invalid(format!("THRU range {lo} to {hi} is descending")),
                    ));
                }
                if (hi - lo) > 10_000_000 {
                    return Err(self.error(
                        j,
                        name,
                        FieldProblem::Invalid(format!("THRU range {lo} to {hi} is too long")),
                    ));
                }
                out.extend(lo + 1..=hi);
                i = j + 1;
                continue;
            }
            out.push(self.id(i, name)?);
            i += 1;
        }
        Ok(out)
    }

    /// Fail if any field after `last` holds data the card does not define.
    pub fn no_fields_after(&self, last: usize) -> Result<(), BdfError> {
        let after = self.card.spans.get(last..).unwrap_or(&[]);
        match after.iter().position(|s| s.start != s.end) {
            None => Ok(()),
            Some(k) => {
                let i = last + 1 + k;
                Err(self.error(
                    i,
                    "unused",
                    FieldProblem::Unexpected(self.text(i).to_string()),
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components() {
        assert_eq!(Components::parse("123456"), Some(Components::ALL));
        assert_eq!(Components::parse("0"), Some(Components::NONE));
        assert_eq!(
            Components::parse("135").unwrap().dofs().collect::<Vec<_>>(),
            vec![0, 2, 4]
        );
        assert_eq!(Components::parse("1123"), None);
        assert_eq!(Components::parse("17"), None);
        assert_eq!(Components::parse("12.").map(|c| c.0), None);
        assert_eq!(Components(0b101).to_string(), "13");
    }
}
