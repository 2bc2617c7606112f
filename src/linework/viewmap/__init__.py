"""From a Scene to the view map: feature lines, their graph and their visibility."""
