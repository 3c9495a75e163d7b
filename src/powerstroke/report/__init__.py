"""The reproduction of the thesis's figures and its HTML report."""

from .reproduce import Reproduction, reproduce

__all__ = ["Reproduction", "reproduce"]
