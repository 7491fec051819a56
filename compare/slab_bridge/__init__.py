"""The slab-bridge study (--study slab-bridge): Section 5's hinge-jointed slab deck through phi."""
