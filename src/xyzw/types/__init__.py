"""The value types, each over kernel calls: vector → rotation → transform → euler, quaternion → camera.
A module imports only the types before it; conversions point downward."""
