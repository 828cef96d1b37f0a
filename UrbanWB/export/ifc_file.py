"""The IFC model the writer fills: an ifcopenshell.file whose entities are made by a shorter
path. ifcopenshell's own `create_entity` sets each attribute through its undo journal, and
looks up the journal through a new Python wrapper of the file every time: 12-50 us an entity
against 4-11 here (a city's IFC is about 120 entities a building). The values go to the same
C++ setter, which checks their types against the schema as before. The writer keeps no undo
journal (it never starts a transaction), so nothing is lost."""

import ifcopenshell

NO_ATTRIBUTE = 0xFFFFFFFF  # what get_argument_index says of a name the entity does not have


class IfcFile(ifcopenshell.file):
    def create_entity(self, type, *args, **kwargs):
        e = self.create(type, -1)
        if len(args) > len(e):
            raise ValueError(
                f"entity instance of type '{e.is_a(True)}' has only {len(e)} attributes "
                f"but {len(args)} were given"
            )
        for i, value in enumerate(args):
            if value is not None:
                e.set_attribute_value_py(i, value)
        for name, value in kwargs.items():
            i = e.get_argument_index(name)
            if i == NO_ATTRIBUTE:
                raise ValueError(
                    f"entity instance of type '{e.is_a(True)}' has no attribute {name}"
                )
            if value is not None:
                e.set_attribute_value_py(i, value)
        return e
