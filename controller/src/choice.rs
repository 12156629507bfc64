//! Closed sets of named choices (the law, the derivative model, the trajectory kind, ...).
//!
//! One list per set, [`Choice::ALL`], gives everything that spells the set: the serde names of
//! scenario files, the CLI's `--controller` values and help, and the items of the FMU's
//! `<Enumeration>` types (an item's value is its position in `ALL`). Add a variant to the enum
//! and to its `ALL`, and the compiler points at every `match` that must follow.

/// A closed set of named choices. `name` must equal the variant's serde name (tested).
pub trait Choice: Copy + PartialEq + Sized + 'static {
    /// What one choice is called in messages ("controller law").
    const WHAT: &'static str;
    /// Every choice; the position of a choice is its FMU enumeration value.
    const ALL: &'static [Self];
    /// The serde and CLI name (`ude-numdiff`).
    fn name(self) -> &'static str;
    /// One line for `--help` and the FMU item's description.
    fn help(self) -> &'static str;

    /// The FMU enumeration value: the position in [`Choice::ALL`].
    fn value(self) -> i64 {
        Self::ALL
            .iter()
            .position(|&c| c == self)
            .expect("every choice is in ALL") as i64
    }
    /// `0 ude, 1 nominal, ...`, for messages.
    fn listing() -> String {
        let items: Vec<String> = Self::ALL
            .iter()
            .map(|c| format!("{} {}", c.value(), c.name()))
            .collect();
        items.join(", ")
    }
    /// The choice called `name`, or an error listing the known ones.
    fn from_name(name: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|c| c.name()).collect();
                format!(
                    "unknown {} '{name}' (known: {})",
                    Self::WHAT,
                    names.join(", ")
                )
            })
    }
    /// The choice with FMU enumeration value `value`, or an error listing the known ones.
    fn from_value(value: i64) -> Result<Self, String> {
        usize::try_from(value)
            .ok()
            .and_then(|i| Self::ALL.get(i).copied())
            .ok_or_else(|| format!("{value} is not a {} ({})", Self::WHAT, Self::listing()))
    }
}

/// `FromStr`, `Display` and `TryFrom<i64>` for a [`Choice`], all through its `ALL`.
#[macro_export]
macro_rules! choice_conversions {
    ($t:ty) => {
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                <$t as $crate::choice::Choice>::from_name(s)
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::choice::Choice::name(*self))
            }
        }
        impl TryFrom<i64> for $t {
            type Error = String;
            fn try_from(value: i64) -> Result<Self, String> {
                <$t as $crate::choice::Choice>::from_value(value)
            }
        }
    };
}
