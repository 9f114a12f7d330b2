"""syndrill: a procedural cordless drill and gripping hand, rendered for training and testing."""
