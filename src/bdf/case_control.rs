//! Executive and case control: `SOL`, `CEND`, `SUBCASE n` (or `SUBCASE = n`), `LOAD =`,
//! `SPC =`, `MPC =`, `METHOD =`, the aeroelastic requests `TRIM =`, `FMETHOD =`, `GUST =`, `DLOAD =` and
//! `ANALYSIS =`, `TITLE`, `SUBTITLE`, `LABEL`. Commands before the first SUBCASE apply to every subcase
//! unless a subcase sets its own. Other commands (output requests and the like) are kept and
//! listed, but have no effect.

use super::error::{BdfError, Location};
use super::issue::{Issue, Scope};
use nom::{
    IResult, Parser,
    bytes::complete::{take_till, take_while, take_while1},
    character::complete::{char, space0},
    combinator::{opt, rest},
    sequence::delimited,
};

/// One subcase: the load and constraint sets it selects.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Subcase {
    pub id: u32,
    pub load: Option<u32>,
    pub spc: Option<u32>,
    /// Multipoint-constraint set (MPC/MPCADD cards, which flexrom does not model).
    pub mpc: Option<u32>,
    pub method: Option<u32>,
    /// Static aeroelastic trim condition (TRIM card id).
    pub trim: Option<u32>,
    /// Flutter request (FLUTTER card id).
    pub fmethod: Option<u32>,
    /// Gust (GUST card id).
    pub gust: Option<u32>,
    /// Dynamic load set (TLOAD/DLOAD id).
    pub dload: Option<u32>,
    /// `ANALYSIS = SAERO | FLUTTER | ...`, upper case.
    pub analysis: Option<String>,
    pub title: Option<String>,
    pub subtitle: Option<String>,
    pub label: Option<String>,
}

/// The case control section of a deck.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct CaseControl {
    /// Solution sequence from the executive section (`SOL 101`), if any.
    pub sol: Option<String>,
    /// Defaults set above the first SUBCASE.
    pub global: Subcase,
    /// Subcases in input order, with the global defaults filled in.
    pub subcases: Vec<Subcase>,
    /// Commands without effect in flexrom (name only).
    pub ignored: Vec<String>,
    /// Lines that are not case control commands (skipped).
    #[serde(skip)]
    pub issues: Vec<Issue>,
}

/// `KEY`, `KEY(options)`, then an optional `= value`.
fn command(i: &str) -> IResult<&str, (&str, Option<&str>)> {
    let (i, _) = space0(i)?;
    let (i, key) = take_while1(|c: char| c.is_ascii_alphanumeric() || c == '_').parse(i)?;
    let (i, _) = space0(i)?;
    let (i, _) = opt(delimited(char('('), take_till(|c| c == ')'), char(')'))).parse(i)?;
    let (i, _) = space0(i)?;
    let (i, value) =
        opt((char('='), space0, rest).map(|(_, _, v): (char, &str, &str)| v)).parse(i)?;
    Ok((i, (key, value)))
}

fn subcase_id(i: &str) -> IResult<&str, &str> {
    let (i, _) = space0(i)?;
    let (i, d) = take_while1(|c: char| c.is_ascii_digit()).parse(i)?;
    let (i, _) = take_while(|c: char| c == ' ').parse(i)?;
    Ok((i, d))
}

impl CaseControl {
    /// Feed one case-control line (comment already removed).
    pub fn line(&mut self, text: &str, loc: &Location) -> Result<(), BdfError> {
        let t = text.trim();
        if t.is_empty() {
            return Ok(());
        }
        let err = |msg: String| BdfError::CaseControl {
            loc: loc.clone(),
            msg,
        };
        let Ok((_, (key, value))) = command(t) else {
            self.issues.push(Issue::at(
                loc.clone(),
                None,
                Scope::Reading,
                format!("case control line '{t}' is not a command: skipped"),
            ));
            return Ok(());
        };
        let key_up = key.to_ascii_uppercase();
        if key_up == "SUBCASE" || key_up == "SUBC" {
            // `SUBCASE 10` and `SUBCASE = 10`.
            let arg = t[key.len()..].trim_start();
            let arg = arg.strip_prefix('=').unwrap_or(arg);
            let (_, d) =
                subcase_id(arg).map_err(|_| err(format!("SUBCASE needs an integer id: '{t}'")))?;
            let id: u32 = d
                .parse()
                .map_err(|_| err(format!("bad SUBCASE id '{d}'")))?;
            if id == 0 || self.subcases.iter().any(|s| s.id == id) {
                return Err(err(format!("SUBCASE {id} is zero or defined twice")));
            }
            let mut s = self.global.clone();
            s.id = id;
            self.subcases.push(s);
            return Ok(());
        }
        let target = match self.subcases.last_mut() {
            Some(s) => s,
            None => &mut self.global,
        };
        let int_value = |v: Option<&str>| -> Result<u32, BdfError> {
            let v = v.map(str::trim).unwrap_or("");
            v.parse::<u32>()
                .map_err(|_| err(format!("{key_up} needs a positive set id, found '{v}'")))
        };
        match key_up.as_str() {
            "LOAD" => target.load = Some(int_value(value)?),
            "SPC" => target.spc = Some(int_value(value)?),
            "MPC" => target.mpc = Some(int_value(value)?),
            "METHOD" | "METH" => target.method = Some(int_value(value)?),
            "TRIM" => target.trim = Some(int_value(value)?),
            "FMETHOD" | "FMETH" => target.fmethod = Some(int_value(value)?),
            "GUST" => target.gust = Some(int_value(value)?),
            "DLOAD" => target.dload = Some(int_value(value)?),
            "ANALYSIS" | "ANAL" => {
                let v = value.map(str::trim).unwrap_or("");
                if v.is_empty() || !v.bytes().all(|b| b.is_ascii_alphanumeric()) {
                    return Err(err(format!(
                        "ANALYSIS needs a name (SAERO, FLUTTER, ...), found '{v}'"
                    )));
                }
                target.analysis = Some(v.to_ascii_uppercase());
            }
            "TITLE" => target.title = value.map(|v| v.trim().to_string()),
            "SUBTITLE" | "SUBT" => target.subtitle = value.map(|v| v.trim().to_string()),
            "LABEL" | "LABE" => target.label = value.map(|v| v.trim().to_string()),
            _ => {
                if !self.ignored.contains(&key_up) {
                    self.ignored.push(key_up);
                }
            }
        }
        Ok(())
    }

    /// Subcases to solve: the explicit ones, or a single subcase 1 from the global settings
    /// when the deck has none but selects a load or constraint set.
    pub fn effective_subcases(&self) -> Vec<Subcase> {
        if !self.subcases.is_empty() {
            return self.subcases.clone();
        }
        let g = &self.global;
        if g.load.is_some()
            || g.spc.is_some()
            || g.mpc.is_some()
            || g.method.is_some()
            || g.trim.is_some()
            || g.fmethod.is_some()
            || g.gust.is_some()
            || g.dload.is_some()
        {
            let mut s = self.global.clone();
            s.id = 1;
            return vec![s];
        }
        Vec::new()
    }
}

impl CaseControl {
    /// The solution sequence's number (`SOL 145`; the names SESTATIC, SEMODES, SEFLUTTR and SEAERO as 101, 103,
    /// 145 and 146), if the executive section gives one.
    pub fn sol_number(&self) -> Option<u32> {
        let s = self.sol.as_deref()?.trim();
        let word = s.split_whitespace().next()?.to_ascii_uppercase();
        match word.as_str() {
            "SESTATIC" => Some(101),
            "SEMODES" => Some(103),
            "SEFLUTTR" => Some(145),
            "SEAERO" => Some(146),
            w => w.parse().ok(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn subcases_inherit_globals() {
        let loc = Location {
            file: PathBuf::from("x").into(),
            line: 1,
        };
        let mut cc = CaseControl::default();
        for l in [
            "TITLE = wing",
            "SPC = 1",
            "DISP(PLOT) = ALL",
            "SUBCASE 10",
            "LOAD=5",
            "LABEL = tip",
            "SUBCASE 20",
            "  LOAD = 6",
            "SPC = 2",
        ] {
            cc.line(l, &loc).unwrap();
        }
        assert_eq!(cc.subcases.len(), 2);
        assert_eq!(cc.subcases[0].spc, Some(1));
        assert_eq!(cc.subcases[0].load, Some(5));
        assert_eq!(cc.subcases[0].title.as_deref(), Some("wing"));
        assert_eq!(cc.subcases[1].spc, Some(2));
        assert_eq!(cc.ignored, vec!["DISP".to_string()]);
        assert!(cc.line("LOAD = x", &loc).is_err());
        assert!(cc.line("SUBCASE 10", &loc).is_err());
        cc.line("SUBCASE = 30", &loc).unwrap();
        cc.line("MPC = 4", &loc).unwrap();
        assert_eq!((cc.subcases[2].id, cc.subcases[2].mpc), (30, Some(4)));
        cc.line("= 3 THRU 7", &loc).unwrap();
        assert_eq!(cc.issues.len(), 1);
    }

    #[test]
    fn aeroelastic_requests_per_subcase() {
        let loc = Location {
            file: PathBuf::from("x").into(),
            line: 1,
        };
        let mut cc = CaseControl {
            sol: Some("145".into()),
            ..Default::default()
        };
        for l in [
            "FMETHOD = 30",
            "SUBCASE 1",
            "TRIM = 1",
            "ANALYSIS = saero",
            "SUBCASE 2",
            "GUST = 4",
            "DLOAD=5",
        ] {
            cc.line(l, &loc).unwrap();
        }
        assert_eq!(cc.sol_number(), Some(145));
        let (a, b) = (&cc.subcases[0], &cc.subcases[1]);
        assert_eq!(
            (a.fmethod, a.trim, a.analysis.as_deref()),
            (Some(30), Some(1), Some("SAERO"))
        );
        assert_eq!(
            (b.fmethod, b.trim, b.gust, b.dload),
            (Some(30), None, Some(4), Some(5))
        );
        let e = cc.line("TRIM = one", &loc).unwrap_err().to_string();
        assert!(e.contains("TRIM needs a positive set id"), "{e}");
        assert!(cc.line("ANALYSIS =", &loc).is_err());
        let only = CaseControl {
            global: Subcase {
                fmethod: Some(3),
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(only.effective_subcases()[0].fmethod, Some(3));
    }
}
