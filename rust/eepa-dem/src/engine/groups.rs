//! `group`: LIGGGHTS' static groups (group.cpp). A group is a bit of every particle's mask; the
//! command sets the bit of the particles a style selects, adding to what the group holds
//! (`delete` frees it). Up to 32 groups, `all` first; a freed slot is reused by the next group.

use super::Engine;
use crate::scene::parse::integer;

/// LIGGGHTS' MAX_GROUP.
const MAX_GROUPS: usize = 32;

/// What refers to groups by name: fixes, computes and dumps, keyed `fix ID` etc.
pub type GroupUsers = Vec<(String, String)>;

impl Engine {
    /// Record that `user` (e.g. `fix ID`) works on group `group` (replacing its earlier entry).
    pub(super) fn uses_group(&mut self, user: String, group: &str) {
        self.group_users.retain(|(u, _)| *u != user);
        self.group_users.push((user, group.to_string()));
    }

    /// `user` is gone.
    pub(super) fn releases_group(&mut self, user: &str) {
        self.group_users.retain(|(u, _)| u != user);
    }

    pub(super) fn group(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_none() {
            return Err("Group command before simulation box is defined".into());
        }
        if args.len() < 2 {
            return Err("expected 'group ID style args' (styles: region, type, id, subtract, union, intersect, delete, initialize)".into());
        }
        let (name, style, rest) = (args[0].as_str(), args[1].as_str(), &args[2..]);
        if style == "delete" {
            return self.delete_group(name, rest);
        }
        let slot = match self.groups.iter().position(|g| g == name) {
            Some(k) => k,
            None => {
                let k = match self.groups.iter().position(|g| g.is_empty()) {
                    Some(free) => free,
                    None if self.groups.len() < MAX_GROUPS => {
                        self.groups.push(String::new());
                        self.groups.len() - 1
                    }
                    None => return Err(format!("Too many groups (LIGGGHTS allows {MAX_GROUPS}, 'all' included)")),
                };
                k
            }
        };
        // Select before the group exists, so that a failed command leaves no group behind.
        let selected = self.select(style, rest)?;
        self.groups[slot] = name.to_string();
        let bit = 1u32 << slot;
        let mask = &mut self.scene.particles.mask;
        for (m, s) in mask.iter_mut().zip(&selected) {
            if *s {
                *m |= bit;
            }
        }
        let count = mask.iter().filter(|&&m| m & bit != 0).count();
        self.out.line(&format!("{count} atoms in group {name}"));
        Ok(())
    }

    /// Which particles group style `style` with arguments `rest` selects.
    fn select(&self, style: &str, rest: &[String]) -> Result<Vec<bool>, String> {
        let p = &self.scene.particles;
        let n = p.len();
        match style {
            "region" => {
                let [region] = rest else {
                    return Err("expected 'group ID region REGION-ID'".into());
                };
                let r = self.scene.region(region).map_err(|_| format!("Group region ID '{region}' does not exist"))?;
                Ok(p.x.iter().map(|&x| r.contains(x)).collect())
            }
            "type" | "id" => {
                let attribute: Vec<i64> = if style == "type" {
                    p.kind.iter().map(|&t| t as i64).collect()
                } else {
                    p.id.iter().map(|&t| t as i64).collect()
                };
                let keep = attribute_filter(style, rest)?;
                Ok(attribute.iter().map(|&a| keep(a)).collect())
            }
            "subtract" | "union" | "intersect" => {
                let min = if style == "union" { 1 } else { 2 };
                if rest.len() < min {
                    return Err(format!("group {style} needs at least {min} group IDs"));
                }
                let bits = rest.iter().map(|g| self.groupbit(g).map_err(|_| format!("Group ID '{g}' does not exist"))).collect::<Result<Vec<u32>, _>>()?;
                Ok(p.mask
                    .iter()
                    .map(|&m| match style {
                        "union" => bits.iter().any(|&b| m & b != 0),
                        "intersect" => bits.iter().all(|&b| m & b != 0),
                        _ => m & bits[0] != 0 && bits[1..].iter().all(|&b| m & b == 0),
                    })
                    .collect())
            }
            "initialize" if rest.is_empty() => Ok(vec![false; n]),
            "initialize" => Err("group ID initialize takes no arguments".into()),
            "molecule" | "variable" => Err(format!("group style '{style}' is not supported (region, type, id, subtract, union, intersect, delete, initialize)")),
            other => Err(format!("group style '{other}' is unknown (region, type, id, subtract, union, intersect, delete, initialize)")),
        }
    }

    fn delete_group(&mut self, name: &str, rest: &[String]) -> Result<(), String> {
        if !rest.is_empty() {
            return Err("group ID delete takes no arguments".into());
        }
        let k = self.groups.iter().position(|g| g == name).ok_or_else(|| format!("Could not find group delete group ID '{name}'"))?;
        if k == 0 {
            return Err("Cannot delete group all".into());
        }
        if let Some((user, _)) = self.group_users.iter().find(|(_, g)| g == name) {
            return Err(format!("Cannot delete group {name}: {user} uses it"));
        }
        let bit = 1u32 << k;
        self.scene.particles.mask.iter_mut().for_each(|m| *m &= !bit);
        self.groups[k].clear();
        Ok(())
    }
}

/// The test of `group ID type|id` arguments: a list of values and ranges `A:B[:D]`, or one
/// condition `< N`, `<= N`, `> N`, `>= N`, `<> A B` (LIGGGHTS 3.8 has no `==`/`!=` here).
fn attribute_filter(style: &str, rest: &[String]) -> Result<Box<dyn Fn(i64) -> bool>, String> {
    if rest.is_empty() {
        return Err(format!("expected 'group ID {style} values...' or a condition (<, <=, >, >=, <>)"));
    }
    let value = |s: &str| integer(s, &format!("group {style} value"));
    if matches!(rest[0].as_str(), "<" | "<=" | ">" | ">=" | "<>") {
        let op = rest[0].clone();
        let want = if op == "<>" { 3 } else { 2 };
        if rest.len() != want {
            return Err(format!("group {style} {op} takes {} value(s)", want - 1));
        }
        let a = value(&rest[1])?;
        let b = if op == "<>" { value(&rest[2])? } else { 0 };
        return Ok(Box::new(move |x| match op.as_str() {
            "<" => x < a,
            "<=" => x <= a,
            ">" => x > a,
            ">=" => x >= a,
            _ => x >= a && x <= b,
        }));
    }
    let mut ranges = Vec::new();
    for word in rest {
        let parts: Vec<&str> = word.split(':').collect();
        let (start, stop, delta) = match parts.as_slice() {
            [one] => (value(one)?, value(one)?, 1),
            [a, b] => (value(a)?, value(b)?, 1),
            [a, b, d] => (value(a)?, value(b)?, value(d)?),
            _ => return Err(format!("group {style} range '{word}': expected A, A:B or A:B:D")),
        };
        if delta <= 0 {
            return Err(format!("group {style} range '{word}': the increment must be positive"));
        }
        ranges.push((start, stop, delta));
    }
    Ok(Box::new(move |x| ranges.iter().any(|&(a, b, d)| x >= a && x <= b && (x - a) % d == 0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        let mut e = Engine::default();
        for line in [
            "atom_style granular",
            "region box block 0 10 0 10 0 10 units box",
            "create_box 2 box",
            "region low block 0 10 0 10 0 5 units box",
        ] {
            let words: Vec<String> = line.split_whitespace().map(String::from).collect();
            e.execute(&words[0], &words[1..]).unwrap();
        }
        for k in 0..10 {
            let words: Vec<String> = format!("create_atoms {} single 1 1 {}.5 units box", 1 + k % 2, k).split_whitespace().map(String::from).collect();
            e.execute(&words[0], &words[1..]).unwrap();
        }
        e
    }

    fn run(e: &mut Engine, line: &str) -> Result<(), String> {
        let words: Vec<String> = line.split_whitespace().map(String::from).collect();
        e.execute(&words[0], &words[1..])
    }

    fn members(e: &Engine, name: &str) -> Vec<u32> {
        let bit = e.groupbit(name).unwrap();
        let p = &e.scene.particles;
        (0..p.len()).filter(|&i| p.mask[i] & bit != 0).map(|i| p.id[i]).collect()
    }

    #[test]
    fn styles_select_as_liggghts_does() {
        let mut e = engine();
        run(&mut e, "group low region low").unwrap();
        assert_eq!(members(&e, "low"), [1, 2, 3, 4, 5]);
        run(&mut e, "group two type 2").unwrap();
        assert_eq!(members(&e, "two"), [2, 4, 6, 8, 10]);
        run(&mut e, "group some id 1:9:4 10").unwrap();
        assert_eq!(members(&e, "some"), [1, 5, 9, 10]);
        run(&mut e, "group between id <> 3 5").unwrap();
        assert_eq!(members(&e, "between"), [3, 4, 5]);
        run(&mut e, "group big id > 8").unwrap();
        assert_eq!(members(&e, "big"), [9, 10]);
        run(&mut e, "group lowtwo intersect low two").unwrap();
        assert_eq!(members(&e, "lowtwo"), [2, 4]);
        run(&mut e, "group lowone subtract low two").unwrap();
        assert_eq!(members(&e, "lowone"), [1, 3, 5]);
        run(&mut e, "group either union lowone big").unwrap();
        assert_eq!(members(&e, "either"), [1, 3, 5, 9, 10]);
        // A second command adds to the group.
        run(&mut e, "group big id 1").unwrap();
        assert_eq!(members(&e, "big"), [1, 9, 10]);
        run(&mut e, "group empty initialize").unwrap();
        assert!(members(&e, "empty").is_empty());
    }

    #[test]
    fn delete_frees_the_slot_unless_something_uses_the_group() {
        let mut e = engine();
        run(&mut e, "group low region low").unwrap();
        run(&mut e, "fix integr low nve/sphere").unwrap();
        let err = run(&mut e, "group low delete").unwrap_err();
        assert!(err.contains("Cannot delete group low: fix integr uses it"), "{err}");
        run(&mut e, "unfix integr").unwrap();
        run(&mut e, "group low delete").unwrap();
        assert!(e.groupbit("low").is_err());
        assert!(e.scene.particles.mask.iter().all(|&m| m == 1));
        run(&mut e, "group again type 1").unwrap();
        assert_eq!(e.groupbit("again").unwrap(), 2, "the freed slot is reused");
        assert_eq!(run(&mut e, "group all delete").unwrap_err(), "Cannot delete group all");
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let mut e = engine();
        for (line, want) in [
            ("group g region nowhere", "Group region ID 'nowhere' does not exist"),
            ("group g type", "expected 'group ID type values...'"),
            ("group g id 1:x", "group id value"),
            ("group g id 5:1:0", "the increment must be positive"),
            ("group g id <> 3", "takes 2 value(s)"),
            ("group g subtract all", "needs at least 2 group IDs"),
            ("group g union nope", "Group ID 'nope' does not exist"),
            ("group g molecule 1", "'molecule' is not supported"),
            ("group g sphere", "'sphere' is unknown"),
            ("group nope delete", "Could not find group delete group ID 'nope'"),
        ] {
            let err = run(&mut e, line).unwrap_err();
            assert!(err.contains(want), "{line}: {err}");
        }
        assert!(e.groupbit("g").is_err(), "a failed command leaves no group");
        for k in 1..32 {
            run(&mut e, &format!("group g{k} type 1")).unwrap();
        }
        assert!(run(&mut e, "group one_more type 1").unwrap_err().contains("Too many groups"));
        let mut fresh = Engine::default();
        assert!(run(&mut fresh, "group g type 1").unwrap_err().contains("before simulation box"));
    }
}
