# UrbanWB workbench registration; everything GUI lives in UrbanWB/gui/.


class UrbanWorkbench(Workbench):  # noqa: F821 (FreeCAD injects Workbench)
    MenuText = "Urban"
    ToolTip = "3-D city models of CAD solids from GIS building footprints"

    def __init__(self):
        import os

        import UrbanWB

        self.__class__.Icon = os.path.join(
            os.path.dirname(os.path.dirname(UrbanWB.__file__)), "icons", "UrbanWB_Workbench.svg"
        )

    def Initialize(self):
        from UrbanWB.gui import commands

        names = commands.register()
        self.appendToolbar("Urban", names)
        self.appendMenu("Urban", names)
        import os

        import UrbanWB
        from UrbanWB.gui.preferences_page import PreferencesPage

        # the preferences' group icon is looked up by name: preferences-urban
        Gui.addIconPath(  # noqa: F821
            os.path.join(os.path.dirname(os.path.dirname(UrbanWB.__file__)), "icons")
        )
        Gui.addPreferencePage(PreferencesPage, "Urban")  # noqa: F821

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(UrbanWorkbench())  # noqa: F821

# Documents saved by the batch open with hidden objects unless someone shows them.
from UrbanWB.gui import view_providers as _urbanwb_vp  # noqa: E402

_urbanwb_vp.install_restore_observer()
