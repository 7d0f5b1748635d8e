//! Ids from the BDF and dense indices into the model's arrays are different types.

/// A grid point id as written in the BDF.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct GridId(pub u32);

/// Dense index of a grid point in [`crate::model::Model::grids`].
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct NodeIndex(pub usize);

impl std::fmt::Display for GridId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// Where each id was given among its cards (0-based positions): a table indexed by id when the
/// ids are compact, as decks number them, a hash map for the others. The two answer alike; the
/// table spares a hash and a random memory access per lookup in large decks.
#[derive(Debug, Clone, Default)]
pub struct IdIndex {
    /// `table[id]` is the position, `u32::MAX` for none; empty when the ids are not compact.
    table: Vec<u32>,
    /// Ids beyond the table.
    map: rustc_hash::FxHashMap<u32, u32>,
    len: usize,
}

impl IdIndex {
    /// An empty index for `count` ids of at most `max_id`.
    pub(crate) fn for_ids(count: usize, max_id: u32) -> IdIndex {
        let compact = (max_id as usize) < 16 * count + 4096;
        IdIndex {
            table: if compact {
                vec![u32::MAX; max_id as usize + 1]
            } else {
                Vec::new()
            },
            map: if compact {
                Default::default()
            } else {
                rustc_hash::FxHashMap::with_capacity_and_hasher(count, Default::default())
            },
            len: 0,
        }
    }

    /// Record `id` at `pos`; returns the earlier position of `id` (and keeps it) if it had one.
    pub(crate) fn insert(&mut self, id: u32, pos: usize) -> Option<usize> {
        let pos = pos as u32;
        let earlier = match self.table.get_mut(id as usize) {
            Some(slot) if *slot == u32::MAX => {
                *slot = pos;
                None
            }
            Some(slot) => Some(*slot),
            None => match self.map.entry(id) {
                std::collections::hash_map::Entry::Occupied(e) => Some(*e.get()),
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(pos);
                    None
                }
            },
        };
        if earlier.is_none() {
            self.len += 1;
        }
        earlier.map(|p| p as usize)
    }

    /// The position of `id`, if it was given.
    pub fn get(&self, id: u32) -> Option<usize> {
        let p = match self.table.get(id as usize) {
            Some(&p) => p,
            None => *self.map.get(&id)?,
        };
        (p != u32::MAX).then_some(p as usize)
    }

    /// True when `id` was given.
    pub fn contains(&self, id: u32) -> bool {
        self.get(id).is_some()
    }

    /// Number of ids.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no id was given.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

#[cfg(test)]
mod tests {
    use super::IdIndex;

    #[test]
    fn compact_and_sparse_indices_answer_alike() {
        let ids = [7u32, 3, 1_000_000_000, 12, 3];
        // The first has a table up to 1000 (the large id goes to the map), the second no table.
        let mut compact = IdIndex::for_ids(10_000, 1000);
        let mut sparse = IdIndex::for_ids(5, 1_000_000_000);
        for idx in [&mut compact, &mut sparse] {
            let earlier: Vec<Option<usize>> = ids
                .iter()
                .enumerate()
                .map(|(i, &id)| idx.insert(id, i))
                .collect();
            assert_eq!(earlier, vec![None, None, None, None, Some(1)]);
            assert_eq!(idx.len(), 4);
            assert_eq!(idx.get(12), Some(3));
            assert_eq!(idx.get(3), Some(1));
            assert_eq!(idx.get(1_000_000_000), Some(2));
            assert!(!idx.contains(8));
            assert!(!idx.contains(u32::MAX));
        }
    }
}
