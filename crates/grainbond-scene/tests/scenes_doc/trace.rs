//! The scene file format as serde sees it: every struct and enum a scene file can hold, with
//! its fields or variants, found by deserializing a [`Scene`](grainbond_scene::Scene) from a
//! tracer that makes up every value and records every name serde asks for. Nothing is listed
//! by hand: a field or a variant added to any type reachable from the scene is found.
//!
//! Each pass deserializes one whole scene; an enum met on a pass takes a variant no pass has
//! taken or, all taken, one beneath which an enum was met that still has such variants (its
//! first where the enum is already being deserialized, which ends recursion as in
//! `Selection::AllOf`), and the passes go on until one takes no new variant.

use serde::de::{self, DeserializeSeed, IntoDeserializer, Visitor};
use std::collections::{BTreeMap, BTreeSet};

/// A type of the format and the names a scene file writes in it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A struct: its field names, in order.
    Struct(Vec<&'static str>),
    /// An enum: its variants, each with the field names of a struct variant (none otherwise).
    Enum(Vec<(&'static str, Vec<&'static str>)>),
}

/// Every type reached, by name.
pub type Registry = BTreeMap<&'static str, Shape>;

/// The types a value of `T` can hold, `T` included.
pub fn trace<T: de::DeserializeOwned>() -> Result<Registry, Error> {
    let mut tracer = Tracer::default();
    loop {
        tracer.new_variants = false;
        T::deserialize(&mut tracer)?;
        if !tracer.new_variants {
            return Ok(tracer.registry);
        }
    }
}

/// Why a value could not be made up (a type that asks for something the tracer cannot give).
#[derive(Debug)]
pub struct Error(String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl de::Error for Error {
    fn custom<M: std::fmt::Display>(message: M) -> Self {
        Error(message.to_string())
    }
}

/// The tracer's state across passes.
#[derive(Default)]
struct Tracer {
    registry: Registry,
    /// The number of variants of each enum met.
    counts: BTreeMap<&'static str, usize>,
    /// The variants of each enum explored so far.
    explored: BTreeMap<&'static str, BTreeSet<usize>>,
    /// The enums met beneath each variant of an enum, on any pass.
    beneath: BTreeMap<(&'static str, usize), BTreeSet<&'static str>>,
    /// The enums being deserialized now and their variants, innermost last.
    stack: Vec<(&'static str, usize)>,
    /// Whether this pass explored a variant no pass had.
    new_variants: bool,
    /// How deep in sequences the current value lies (a guard against recursion through them).
    depth: usize,
    /// The structs and enums being deserialized now, outermost first, for the errors.
    path: Vec<&'static str>,
}

/// Deeper than this, sequences are made up empty.
const MAX_DEPTH: usize = 32;

impl Tracer {
    /// Whether the enum `name` has a variant no pass has taken.
    fn unexplored(&self, name: &str) -> bool {
        let taken = self.explored.get(name).map_or(0, BTreeSet::len);
        self.counts.get(name).is_some_and(|&count| taken < count)
    }

    /// The variant of `name` (of `count`) this encounter takes.
    fn choose(&mut self, name: &'static str, count: usize) -> usize {
        self.counts.insert(name, count);
        for (outer, _) in &self.stack {
            if *outer == name {
                return 0;
            }
        }
        for held in &self.stack {
            self.beneath.entry(*held).or_default().insert(name);
        }
        let explored = self.explored.entry(name).or_default();
        if let Some(k) = (0..count).find(|k| !explored.contains(k)) {
            explored.insert(k);
            self.new_variants = true;
            return k;
        }
        let leads_on = |k: &usize| self.beneath.get(&(name, *k)).is_some_and(|b| b.iter().any(|e| self.unexplored(e)));
        (0..count).find(leads_on).unwrap_or(0)
    }
}

/// Makes up the elements of a sequence, a tuple or a struct's fields: `len` values.
struct Elements<'a> {
    tracer: &'a mut Tracer,
    left: usize,
}

impl<'de> de::SeqAccess<'de> for Elements<'_> {
    type Error = Error;

    fn next_element_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<Option<S::Value>, Error> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.tracer).map(Some)
    }
}

/// Makes up a map of one entry.
struct Entries<'a> {
    tracer: &'a mut Tracer,
    left: usize,
}

impl<'de> de::MapAccess<'de> for Entries<'_> {
    type Error = Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Error> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.tracer).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        seed.deserialize(&mut *self.tracer)
    }
}

/// One variant of an enum, chosen by [`Tracer::choose`].
struct Variant<'a> {
    tracer: &'a mut Tracer,
    enum_name: &'static str,
    name: &'static str,
}

impl<'de> de::EnumAccess<'de> for Variant<'_> {
    type Error = Error;
    type Variant = Self;

    fn variant_seed<V: DeserializeSeed<'de>>(self, seed: V) -> Result<(V::Value, Self), Error> {
        let name: de::value::StrDeserializer<'_, Error> = self.name.into_deserializer();
        Ok((seed.deserialize(name)?, self))
    }
}

impl<'de> de::VariantAccess<'de> for Variant<'_> {
    type Error = Error;

    fn unit_variant(self) -> Result<(), Error> {
        Ok(())
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, Error> {
        seed.deserialize(&mut *self.tracer)
    }

    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_seq(Elements { tracer: self.tracer, left: len })
    }

    fn struct_variant<V: Visitor<'de>>(self, fields: &'static [&'static str], visitor: V) -> Result<V::Value, Error> {
        if let Some(Shape::Enum(variants)) = self.tracer.registry.get_mut(self.enum_name)
            && let Some((_, named)) = variants.iter_mut().find(|(v, _)| *v == self.name)
        {
            *named = fields.to_vec();
        }
        visitor.visit_seq(Elements { tracer: self.tracer, left: fields.len() })
    }
}

impl<'de> de::Deserializer<'de> for &mut Tracer {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Error> {
        Err(Error(format!(
            "a value whose type its data tells (deserialize_any: an untagged or internally tagged enum) cannot be \
             traced; it lies in {}",
            self.path.join(" > ")
        )))
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_bool(false)
    }

    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_u8(1)
    }

    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_u16(1)
    }

    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_u32(1)
    }

    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_u64(1)
    }

    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_i8(1)
    }

    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_i16(1)
    }

    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_i32(1)
    }

    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_i64(1)
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_f32(1.0)
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_f64(1.0)
    }

    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_char('x')
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_str("x")
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_str("x")
    }

    fn deserialize_bytes<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_bytes(b"x")
    }

    fn deserialize_byte_buf<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_bytes(b"x")
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_some(self)
    }

    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, _: &'static str, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _: &'static str, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        let left = usize::from(self.depth < MAX_DEPTH);
        self.depth += 1;
        let value = visitor.visit_seq(Elements { tracer: &mut *self, left });
        self.depth -= 1;
        value
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_seq(Elements { tracer: self, left: len })
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_seq(Elements { tracer: self, left: len })
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_map(Entries { tracer: self, left: 1 })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        self.registry.insert(name, Shape::Struct(fields.to_vec()));
        self.path.push(name);
        let value = visitor.visit_seq(Elements { tracer: &mut *self, left: fields.len() });
        self.path.pop();
        value
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        let known = self.registry.entry(name).or_insert_with(|| Shape::Enum(Vec::new()));
        if let Shape::Enum(list) = known
            && list.is_empty()
        {
            *list = variants.iter().map(|v| (*v, Vec::new())).collect();
        }
        let chosen = self.choose(name, variants.len());
        let variant = variants.get(chosen).ok_or_else(|| Error(format!("enum `{name}` has no variant")))?;
        self.stack.push((name, chosen));
        self.path.push(name);
        let value = visitor.visit_enum(Variant { tracer: &mut *self, enum_name: name, name: variant });
        self.path.pop();
        self.stack.pop();
        value
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_str("x")
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }
}

#[test]
fn the_tracer_finds_variants_beneath_variants_and_ends_recursion() {
    use serde::Deserialize;
    /// The root: a list of a recursive enum.
    #[derive(Deserialize)]
    #[expect(dead_code, reason = "only its format is read")]
    struct Top {
        items: Vec<Outer>,
        flag: bool,
    }
    /// An enum whose struct lies beneath its last variant but one, and which holds itself.
    #[derive(Deserialize)]
    #[expect(dead_code, reason = "only its format is read")]
    enum Outer {
        Plain,
        Deep(Middle),
        Many(Vec<Outer>),
    }
    /// A struct reached through one variant only.
    #[derive(Deserialize)]
    #[expect(dead_code, reason = "only its format is read")]
    struct Middle {
        inner: Inner,
    }
    /// An enum reached through that struct, with a struct variant.
    #[derive(Deserialize)]
    #[expect(dead_code, reason = "only its format is read")]
    enum Inner {
        First,
        Second { a: f64, b: Option<(u32, u32)> },
        Third(String),
    }
    let registry = trace::<Top>().unwrap();
    assert_eq!(registry.len(), 4, "{registry:?}");
    assert_eq!(registry["Top"], Shape::Struct(vec!["items", "flag"]));
    assert_eq!(registry["Middle"], Shape::Struct(vec!["inner"]));
    let inner = Shape::Enum(vec![("First", vec![]), ("Second", vec!["a", "b"]), ("Third", vec![])]);
    assert_eq!(registry["Inner"], inner);
}
