"""The programmable pipeline: elements, iterators, operators over an explicit context, and
running style modules as layers."""
