"""Independent checks of the written files, used only by the tests: IFC (ifcopenshell
validate and geometry), STEP (OCP XCAF read-back) and glb (trimesh)."""
