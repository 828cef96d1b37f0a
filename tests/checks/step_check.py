"""Independent read-back of a STEP file with OCC's XCAF reader (OCP): the names of the
top-level products and the colours set on shapes and faces."""


def step_products(path):  # noqa: C901
    """[(name, {rgb, ...})] of the file's top-level products; colours as rounded rgb."""
    from OCP.IFSelect import IFSelect_ReturnStatus
    from OCP.OCP.collections import Sequence_TDF_Label as TDF_LabelSequence
    from OCP.Quantity import Quantity_Color
    from OCP.STEPCAFControl import STEPCAFControl_Reader
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.XCAFDoc import XCAFDoc_ColorType, XCAFDoc_DocumentTool

    doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    r = STEPCAFControl_Reader()
    r.SetColorMode(True)
    r.SetNameMode(True)
    if r.ReadFile(path) != IFSelect_ReturnStatus.IFSelect_RetDone or not r.Transfer(doc):
        raise RuntimeError(f"cannot read {path}")
    shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    colours = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())

    def name(label):
        attr = TDataStd_Name()
        return (
            attr.Get().ToExtString() if label.FindAttribute(TDataStd_Name.GetID_s(), attr) else ""
        )

    def rgb(c):
        f = Quantity_Color.Convert_LinearRGB_To_sRGB_s  # OCC keeps linear RGB in memory
        return (round(f(c.Red()), 2), round(f(c.Green()), 2), round(f(c.Blue()), 2))

    seen = {}

    def collect(label, out):
        """Colours on the label's shape, on its faces, and down its components (a prototype
        that many instances refer to is looked at once)."""
        from OCP.TCollection import TCollection_AsciiString
        from OCP.TDF import TDF_Tool

        entry = TCollection_AsciiString()
        TDF_Tool.Entry_s(label, entry)
        key = entry.ToCString()
        if key not in seen:
            seen[key] = _collect(label, set())
        out |= seen[key]
        return out

    def _collect(label, out):
        from OCP.TDF import TDF_Label
        from OCP.TopAbs import TopAbs_FACE, TopAbs_SOLID
        from OCP.TopExp import TopExp_Explorer

        c = Quantity_Color()
        if shapes.IsAssembly_s(label):  # its colours are on what its components refer to
            for kind in (XCAFDoc_ColorType.XCAFDoc_ColorSurf, XCAFDoc_ColorType.XCAFDoc_ColorGen):
                if colours.GetColor_s(label, kind, c):
                    out.add(rgb(c))
            kids = TDF_LabelSequence()
            shapes.GetComponents_s(label, kids)
            for i in range(1, kids.Length() + 1):
                target = TDF_Label()
                if shapes.GetReferredShape_s(kids.Value(i), target):
                    collect(target, out)
            return out
        shape = shapes.GetShape_s(label)
        targets = [shape]
        for kind in (TopAbs_SOLID, TopAbs_FACE):  # readers hang colours on either
            exp = TopExp_Explorer(shape, kind)
            while exp.More():
                targets.append(exp.Current())
                exp.Next()
        for t in targets:
            for kind in (XCAFDoc_ColorType.XCAFDoc_ColorSurf, XCAFDoc_ColorType.XCAFDoc_ColorGen):
                if colours.GetColor(t, kind, c):
                    out.add(rgb(c))
        return out

    free = TDF_LabelSequence()
    shapes.GetFreeShapes(free)
    out = []
    for i in range(1, free.Length() + 1):
        lab = free.Value(i)
        if shapes.IsAssembly_s(lab):
            comps = TDF_LabelSequence()
            shapes.GetComponents_s(lab, comps)
            # the writer's products are the components of the top assembly when there is one
            if name(lab) in ("", "City") and comps.Length():
                from OCP.TDF import TDF_Label

                for j in range(1, comps.Length() + 1):
                    target = TDF_Label()
                    shapes.GetReferredShape_s(comps.Value(j), target)
                    out.append((name(target), collect(target, set())))
                continue
        out.append((name(lab), collect(lab, set())))
    return out


def exact_volume(shape, eps=1e-7):
    """Volume (mm3) of a FreeCAD shape by OCC's adaptive integration: FreeCAD's Volume
    integrates B-spline faces only to a few tenths of a percent."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    from UrbanWB.export.step import occ_shape

    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(occ_shape(shape), props, eps)
    return props.Mass()
