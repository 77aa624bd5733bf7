"""Examples of the extension point: controllers written as a user would, outside the core."""
