//! A `serde` serializer that produces nothing and only looks for NaN and infinite floats,
//! remembering where in the value it found one (e.g. `particles[3].radius`).

use std::fmt::{self, Display};

use serde::ser::{self, Serialize};

/// Why the walk stopped.
#[derive(Debug)]
pub(super) enum CheckError {
    /// A non-finite float at `location`.
    NonFinite {
        /// Human-readable location, e.g. `field particles[3].radius`.
        location: String,
        /// The float found there.
        value: f64,
    },
    /// The value's own `Serialize` impl failed.
    Custom(String),
}

impl Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckError::NonFinite { location, value } => write!(f, "{location} is {value}"),
            CheckError::Custom(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for CheckError {}

impl ser::Error for CheckError {
    fn custom<T: Display>(message: T) -> Self {
        CheckError::Custom(message.to_string())
    }
}

/// Walks `value` as serde_json would serialise it; errors at the first non-finite float.
pub(super) fn find_non_finite<T: Serialize + ?Sized>(value: &T) -> Result<(), CheckError> {
    value.serialize(&mut Checker { path: Vec::new() })
}

/// One step into the value: a struct field / map key / enum variant, or a sequence index.
enum Segment {
    Key(String),
    Index(usize),
}

struct Checker {
    path: Vec<Segment>,
}

impl Checker {
    fn check(&self, value: f64) -> Result<(), CheckError> {
        if value.is_finite() {
            return Ok(());
        }
        let mut location = String::new();
        for segment in &self.path {
            match segment {
                Segment::Key(key) if location.is_empty() => location.push_str(key),
                Segment::Key(key) => {
                    location.push('.');
                    location.push_str(key);
                }
                Segment::Index(index) => location.push_str(&format!("[{index}]")),
            }
        }
        let location =
            if location.is_empty() { "the top-level value".to_owned() } else { format!("field `{location}`") };
        Err(CheckError::NonFinite { location, value })
    }

    fn nested<T: Serialize + ?Sized>(&mut self, segment: Segment, value: &T) -> Result<(), CheckError> {
        self.path.push(segment);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

/// A sequence, tuple or struct being walked; `variant` says an enum variant name was pushed.
struct Compound<'a> {
    checker: &'a mut Checker,
    next_index: usize,
    variant: bool,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        let index = self.next_index;
        self.next_index += 1;
        self.checker.nested(Segment::Index(index), value)
    }

    fn finish(self) -> Result<(), CheckError> {
        if self.variant {
            self.checker.path.pop();
        }
        Ok(())
    }
}

/// A map being walked; remembers the last key's name for the following value.
struct MapCompound<'a> {
    checker: &'a mut Checker,
    key: String,
}

/// The key's text as it would appear in JSON (strings unquoted).
fn key_name<T: Serialize + ?Sized>(key: &T) -> String {
    match serde_json::to_value(key) {
        Ok(serde_json::Value::String(text)) => text,
        Ok(other) => other.to_string(),
        Err(_) => "<key>".to_owned(),
    }
}

impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = CheckError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = MapCompound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_bool(self, _: bool) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i128(self, _: i128) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u128(self, _: u128) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_f32(self, value: f32) -> Result<(), CheckError> {
        self.check(f64::from(value))
    }
    fn serialize_f64(self, value: f64) -> Result<(), CheckError> {
        self.check(value)
    }
    fn serialize_char(self, _: char) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), CheckError> {
        self.nested(Segment::Key(variant.to_owned()), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(Some(variant)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<MapCompound<'a>, CheckError> {
        Ok(MapCompound { checker: self, key: String::new() })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(None))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound(Some(variant)))
    }
}

impl Checker {
    /// Starts walking a compound value, first stepping into `variant` if there is one.
    fn compound(&mut self, variant: Option<&'static str>) -> Compound<'_> {
        if let Some(variant) = variant {
            self.path.push(Segment::Key(variant.to_owned()));
        }
        Compound { checker: self, next_index: 0, variant: variant.is_some() }
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), CheckError> {
        self.checker.nested(Segment::Key(key.to_owned()), value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), CheckError> {
        self.checker.nested(Segment::Key(key.to_owned()), value)
    }
    fn end(self) -> Result<(), CheckError> {
        self.finish()
    }
}

impl ser::SerializeMap for MapCompound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), CheckError> {
        self.key = key_name(key);
        self.checker.nested(Segment::Key(format!("{} (map key)", self.key)), key)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        self.checker.nested(Segment::Key(std::mem::take(&mut self.key)), value)
    }
    fn end(self) -> Result<(), CheckError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Serialize;

    use super::{CheckError, find_non_finite};

    fn location<T: Serialize>(value: &T) -> Option<String> {
        match find_non_finite(value) {
            Ok(()) => None,
            Err(CheckError::NonFinite { location, .. }) => Some(location),
            Err(CheckError::Custom(message)) => panic!("unexpected custom error {message}"),
        }
    }

    #[derive(Serialize)]
    struct Particle {
        radius: f64,
        velocity: [f64; 3],
    }

    #[derive(Serialize)]
    enum Event {
        Broken { bond: u32, force: f64 },
        Pair(u32, f32),
    }

    #[test]
    fn finite_values_pass() {
        let value = (1.0, vec![Some(2.0_f32), None], "text", BTreeMap::from([("a", 1.5)]));
        assert_eq!(location(&value), None);
    }

    #[test]
    fn names_nested_struct_fields_and_indices() {
        let particles = vec![
            Particle { radius: 1.0, velocity: [0.0; 3] },
            Particle { radius: 1.0, velocity: [0.0, f64::INFINITY, 0.0] },
        ];
        assert_eq!(location(&particles).as_deref(), Some("field `[1].velocity[1]`"));
        assert_eq!(location(&f64::NAN).as_deref(), Some("the top-level value"));
    }

    #[test]
    fn names_enum_variants_and_map_keys() {
        let broken = Event::Broken { bond: 3, force: f64::NAN };
        assert_eq!(location(&broken).as_deref(), Some("field `Broken.force`"));
        let pair = Event::Pair(3, f32::NEG_INFINITY);
        assert_eq!(location(&pair).as_deref(), Some("field `Pair[1]`"));
        let map = BTreeMap::from([("ok", 1.0), ("bad", f64::NAN)]);
        assert_eq!(location(&map).as_deref(), Some("field `bad`"));
    }
}
