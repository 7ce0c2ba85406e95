"""The wear loop: an outsole worn iteration by iteration, its mesh moved and regenerated, and what it measures."""
