"""What a plugin implements: the material law, friction mechanism, surface, wear law and geometry source contracts."""
