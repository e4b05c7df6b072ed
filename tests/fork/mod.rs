mod impact;
mod invariants;
mod state;
