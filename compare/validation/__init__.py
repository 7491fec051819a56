"""The validation study (python -m compare.run): the method, its readings and the engines on one bridge."""
