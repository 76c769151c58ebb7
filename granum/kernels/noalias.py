"""A Numba compiler pipeline that declares a kernel's array arguments free of aliases."""

from numba.core.compiler import CompilerBase, DefaultPassBuilder


class NoAliasCompiler(CompilerBase):
    """Numba's nopython pipeline with the ``noalias`` flag set."""

    def define_pipelines(self):
        self.state.flags.noalias = True
        return [DefaultPassBuilder.define_nopython_pipeline(self.state)]
