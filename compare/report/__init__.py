"""The report's frame shared by every study: the page layout and styles (frame.py), the output set
(output.py), provenance, the animation, progress and the parameters page."""
