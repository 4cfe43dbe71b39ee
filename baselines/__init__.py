"""Reference policies, the reproduction of the paper's figures, and learned-policy tooling."""
