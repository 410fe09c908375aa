"""The rich consoles of the CLI, guarded against text that would steer the terminal.

Two guards: :func:`escape` (rich markup escaped, so ``[/b]`` neither crashes nor styles), and a
render hook on both consoles that replaces every control character in the text it prints with
U+FFFD (:data:`foon_cli.common.CONTROL`), while rich's own styling, which it emits from styles and
not from the text, is untouched.
"""

from __future__ import annotations

from typing import Any

from rich.console import Console, ConsoleOptions, RenderHook, RenderResult
from rich.markup import escape as _escape_markup
from rich.segment import Segment

from foon_cli.common import CONTROL, plain


def escape(text: object) -> str:
    """Text from a file, safe to put into rich markup."""
    return _escape_markup(plain(text))


class _Sanitized:
    def __init__(self, renderable: Any) -> None:
        self.renderable = renderable

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        for seg in console.render(self.renderable, options):
            if seg.control or not CONTROL.search(seg.text):
                yield seg
            else:
                yield Segment(plain(seg.text), seg.style)


class _Hook(RenderHook):
    def process_renderables(self, renderables: list[Any]) -> list[Any]:
        return [_Sanitized(r) for r in renderables]


console = Console(stderr=False, highlight=False)
err_console = Console(stderr=True, highlight=False)
for _c in (console, err_console):
    _c.push_render_hook(_Hook())
