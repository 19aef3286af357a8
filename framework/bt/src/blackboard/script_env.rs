//! The blackboard as a script environment: `:=` creates in the node's scope, `=` assigns an
//! existing entry, type conflicts are errors.

use super::{Blackboard, ScopeId, Value};
use crate::script::{ScriptEnv, ScriptValue};

/// A script's view of one blackboard scope.
pub struct BlackboardEnv<'a> {
    blackboard: &'a mut Blackboard,
    scope: ScopeId,
}

impl<'a> BlackboardEnv<'a> {
    /// The environment of `scope`.
    pub fn new(blackboard: &'a mut Blackboard, scope: ScopeId) -> Self {
        BlackboardEnv { blackboard, scope }
    }
}

/// Converts an entry's value for a script (`None` for types scripts cannot see).
pub(crate) fn to_script_value(value: &Value) -> Option<ScriptValue> {
    Some(match value {
        Value::Empty => ScriptValue::Empty,
        Value::Int(i) => ScriptValue::Int(*i),
        Value::Double(d) => ScriptValue::Double(*d),
        Value::Bool(b) => ScriptValue::Bool(*b),
        Value::Str(s) => ScriptValue::Str(s.clone()),
        Value::Other(_) => return None,
    })
}

impl ScriptEnv for BlackboardEnv<'_> {
    fn get(&self, name: &str) -> Option<ScriptValue> {
        let slot = self.blackboard.find_present(self.scope, name)?;
        // A non-scalar entry exists but scripts cannot use it: show it as uninitialised.
        Some(to_script_value(self.blackboard.value(slot)).unwrap_or(ScriptValue::Empty))
    }

    fn assign(&mut self, name: &str, value: ScriptValue, create: bool) -> Result<(), String> {
        let slot = match self.blackboard.find_present(self.scope, name) {
            Some(slot) => slot,
            None if create => self.blackboard.create(self.scope, name),
            None => {
                return Err(format!(
                    "the blackboard entry `{name}` doesn't exist yet; use `{name} := …` to create it"
                ));
            }
        };
        let value = match value {
            ScriptValue::Int(i) => Value::Int(i),
            ScriptValue::Double(d) => Value::Double(d),
            ScriptValue::Bool(b) => Value::Bool(b),
            ScriptValue::Str(s) => Value::Str(s),
            ScriptValue::Empty => return Err(format!("cannot assign an empty value to `{name}`")),
        };
        self.blackboard.write(slot, value)
    }
}
