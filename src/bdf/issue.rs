//! Findings that do not stop reading a deck. Each names where it is (file:line, and the card and
//! field where one applies) and what it stops: nothing (a warning), every analysis, or the
//! analysis of one subcase. `flexrom inspect` reports them as warnings; the analysis commands
//! refuse the ones in their way; `--strict` turns every one into an error, as flexrom refused
//! such decks before it read them leniently.

use super::error::Location;

/// What an [`Issue`] stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scope {
    /// Nothing: the deck is read and analysed as if the item were absent (an error only with
    /// `--strict`).
    Reading,
    /// Every analysis (modes, statics, reduced-order model): the structure flexrom would build
    /// is not the structure the deck describes.
    Analysis,
    /// The analysis of this subcase (its LOAD, SPC or MPC selection cannot be honoured).
    Subcase(u32),
}

/// One finding, with its location and the card field it concerns.
#[derive(Debug, Clone, PartialEq, serde::Serialize, thiserror::Error)]
#[error("{}", self.render())]
pub struct Issue {
    /// Where the card or line is; `None` for findings about the case control as a whole.
    pub loc: Option<Location>,
    /// The card name, when the finding is about a card.
    pub card: Option<String>,
    /// Nastran field number (1-10 on its line) and field name, when it is about one field.
    pub field: Option<(usize, &'static str)>,
    pub scope: Scope,
    pub msg: String,
}

impl Issue {
    /// A finding about a whole card or line.
    pub fn at(loc: Location, card: Option<&str>, scope: Scope, msg: String) -> Issue {
        Issue {
            loc: Some(loc),
            card: card.map(str::to_string),
            field: None,
            scope,
            msg,
        }
    }

    fn render(&self) -> String {
        let mut s = String::new();
        if let Some(l) = &self.loc {
            s.push_str(&format!("{l}: "));
        }
        if let Scope::Subcase(id) = self.scope {
            s.push_str(&format!("subcase {id}: "));
        }
        match (&self.card, self.field) {
            (Some(c), Some((f, name))) => s.push_str(&format!("card {c}, field {f} ({name}) ")),
            (Some(c), None) => s.push_str(&format!("{c}: ")),
            _ => {}
        }
        s.push_str(&self.msg);
        s
    }

    /// True when this finding stops the analysis of `subcase` (or of any subcase when `None`).
    pub fn blocks(&self, subcase: Option<u32>) -> bool {
        match self.scope {
            Scope::Reading => false,
            Scope::Analysis => true,
            Scope::Subcase(id) => subcase == Some(id),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn rendering_names_file_line_card_and_field() {
        let loc = Location {
            file: Path::new("a.bdf").into(),
            line: 7,
        };
        let i = Issue {
            loc: Some(loc.clone()),
            card: Some("GRID".into()),
            field: Some((9, "SEID")),
            scope: Scope::Analysis,
            msg: "superelement 3".into(),
        };
        assert_eq!(
            i.to_string(),
            "a.bdf:7: card GRID, field 9 (SEID) superelement 3"
        );
        let s = Issue::at(loc, None, Scope::Subcase(2), "selects SPC = 4".into());
        assert_eq!(s.to_string(), "a.bdf:7: subcase 2: selects SPC = 4");
        assert!(s.blocks(Some(2)) && !s.blocks(Some(1)) && !s.blocks(None));
    }
}
