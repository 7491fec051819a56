"""The 3D deck models beside the single girder: what the slab-bridge and the deck studies share."""
