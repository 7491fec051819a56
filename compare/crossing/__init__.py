"""The crossing study (--study crossing): the truck driving over the block at speed, against the drop."""
