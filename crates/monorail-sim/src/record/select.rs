//! Which channels a scenario records: the default ones, then those `output.channels` selects
//! by glob pattern or group name, in catalog order without duplicates.

use super::catalog::{Catalog, GROUPS};
use crate::error::SimError;

/// The field the patterns are read from.
const FIELD: &str = "output.channels";

/// The channels a run records, as indices into its [`Catalog`] in catalog order: the default
/// channels, every probe's, and every channel a pattern of `output.channels` matches.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Selection {
    pub channels: Vec<usize>,
}

impl Selection {
    /// The default channels and every probe's: what a scenario without patterns records.
    pub fn default_of(catalog: &Catalog) -> Self {
        Self::new(catalog, &[]).unwrap_or_default()
    }

    /// The selection of `patterns` (`output.channels`) in `catalog`. A pattern is a group
    /// name (`"displacement"`, `"roll"`, `"suspension_force"`: the families it stood for) or a
    /// glob (`*` any run of characters, `?` one) that must match at least one channel; each
    /// entry at most once. Errors name the entry and, for a pattern matching nothing, the
    /// three nearest channel names.
    pub fn new(catalog: &Catalog, patterns: &[String]) -> Result<Self, SimError> {
        let groups: Vec<&str> = GROUPS.iter().map(|(g, _)| *g).collect();
        let allowed = format!("one of {groups:?}, each at most once");
        let mut chosen: Vec<bool> = catalog
            .channels
            .iter()
            .map(|c| super::family_of(c.family).default || is_probe(c.family))
            .collect();
        for (i, p) in patterns.iter().enumerate() {
            let field = format!("{FIELD}[{i}]");
            if patterns[..i].contains(p) {
                return Err(SimError::invalid(&field, &allowed, format!("{p:?}")));
            }
            if let Some((_, families)) = GROUPS.iter().find(|(g, _)| g == p) {
                for (c, ch) in catalog.channels.iter().enumerate() {
                    chosen[c] |= families.contains(&ch.family);
                }
                continue;
            }
            let glob = Glob::new(p);
            let mut any = false;
            for (c, ch) in catalog.channels.iter().enumerate() {
                if glob.matches(&ch.name) {
                    chosen[c] = true;
                    any = true;
                }
            }
            if !any {
                let near = nearest(catalog, p, 3);
                return Err(SimError::invalid(
                    &field,
                    &format!(
                        "{allowed}, or a glob pattern (`*` any run of characters, `?` one) \
                         matching a channel name (nearest: {near:?})"
                    ),
                    format!("{p:?}"),
                ));
            }
        }
        Ok(Self {
            channels: (0..chosen.len()).filter(|&c| chosen[c]).collect(),
        })
    }
}

fn is_probe(family: usize) -> bool {
    super::family_of(family).pattern.starts_with("span{k}.x{x}")
}

/// Whether `name` matches the glob `pattern` (`*` any run of characters, `?` one character;
/// everything else literally).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    Glob::new(pattern).matches(name)
}

/// A glob with its runs of `*` collapsed, so matching costs at most
/// `pattern length x name length` steps whatever the pattern.
struct Glob {
    chars: Vec<char>,
    literals: usize,
}

impl Glob {
    fn new(pattern: &str) -> Self {
        let mut chars: Vec<char> = Vec::with_capacity(pattern.len());
        for c in pattern.chars() {
            if !(c == '*' && chars.last() == Some(&'*')) {
                chars.push(c);
            }
        }
        let literals = chars.iter().filter(|&&c| c != '*').count();
        Self { chars, literals }
    }

    /// The classic greedy match with one backtrack point: on a mismatch, the last `*` takes
    /// one more character.
    fn matches(&self, name: &str) -> bool {
        let name: Vec<char> = name.chars().collect();
        if self.literals > name.len() {
            return false;
        }
        let p = &self.chars;
        let (mut i, mut j) = (0, 0);
        let mut star: Option<(usize, usize)> = None;
        while j < name.len() {
            if i < p.len() && (p[i] == '?' || p[i] == name[j]) {
                i += 1;
                j += 1;
            } else if i < p.len() && p[i] == '*' {
                star = Some((i, j));
                i += 1;
            } else if let Some((si, sj)) = star {
                i = si + 1;
                j = sj + 1;
                star = Some((si, sj + 1));
            } else {
                return false;
            }
        }
        p[i..].iter().all(|&c| c == '*')
    }
}

/// The `n` channel names nearest to `pattern` by edit distance (ties in catalog order).
fn nearest(catalog: &Catalog, pattern: &str, n: usize) -> Vec<String> {
    // A pattern far longer than any name is as far from each: its head ranks them.
    let longest = catalog
        .channels
        .iter()
        .map(|c| c.name.len())
        .max()
        .unwrap_or(0);
    let head: Vec<char> = pattern.chars().take(2 * longest + 1).collect();
    let mut ranked: Vec<(usize, usize)> = catalog
        .channels
        .iter()
        .enumerate()
        .map(|(c, ch)| {
            (
                edit_distance(&head, &ch.name.chars().collect::<Vec<_>>()),
                c,
            )
        })
        .collect();
    ranked.sort();
    ranked
        .into_iter()
        .take(n)
        .map(|(_, c)| catalog.channels[c].name.clone())
        .collect()
}

/// Levenshtein distance: insertions, deletions and substitutions of one character.
pub(super) fn edit_distance(a: &[char], b: &[char]) -> usize {
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}
