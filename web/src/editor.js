// editor.js: the YAML editor (CodeMirror 6): syntax colours, the markers of /api/check's
// diagnostics at their line:col, and completion of keys and values from the JSON Schema.

import { EditorState } from "@codemirror/state";
import { EditorView, keymap, lineNumbers, highlightActiveLine, drawSelection,
         highlightActiveLineGutter } from "@codemirror/view";
import { defaultKeymap, history, historyKeymap, indentWithTab } from "@codemirror/commands";
import { syntaxHighlighting, defaultHighlightStyle, bracketMatching, indentOnInput } from "@codemirror/language";
import { yaml } from "@codemirror/lang-yaml";
import { autocompletion, completionKeymap, closeBrackets } from "@codemirror/autocomplete";
import { lintGutter, setDiagnostics } from "@codemirror/lint";
import { yamlContext, suggest } from "./schema.js";

const SEVERITY = { error: "error", warning: "warning", note: "info" };

function schemaSource(getSchema, getExtra) {
  // The completion source: the word before the cursor, completed from the schema at the
  // cursor's place in the YAML (plus getExtra()'s words, e.g. parameter names, for values).
  return (ctx) => {
    const schema = getSchema();
    const word = ctx.matchBefore(/[\w.\-]*/);
    if (!schema || !word || (word.from === word.to && !ctx.explicit)) return null;
    const where = yamlContext(ctx.state.doc.toString(), word.from);
    const options = suggest(schema, where);
    if (!where.atKey && !options.length) {
      for (const w of getExtra()) options.push({ label: w.label, type: "variable", detail: w.detail });
    }
    if (!options.length) return null;
    return { from: word.from, options, validFor: /^[\w.\-]*$/ };
  };
}

export function createEditor(parent, { text, onChange, onSave, getSchema, getExtra = () => [] }) {
  // The editor in `parent`; onChange(text) on every edit (the caller debounces), onSave()
  // on Ctrl-S (Cmd-S).
  // the editor's parts, kept to build a fresh state when another file is opened
  const extensions = [
    lineNumbers(), highlightActiveLineGutter(), highlightActiveLine(), drawSelection(),
    history(), indentOnInput(), bracketMatching(), closeBrackets(),
    syntaxHighlighting(defaultHighlightStyle, { fallback: true }),
    yaml(),
    EditorView.lineWrapping,          // a long flow mapping wraps: no sideways scrolling
    autocompletion({ override: [schemaSource(getSchema, getExtra)], activateOnTyping: true }),
    lintGutter(),
    keymap.of([{ key: "Mod-s", preventDefault: true, run: () => { if (onSave) onSave(); return true; } },
               ...completionKeymap, ...defaultKeymap, ...historyKeymap, indentWithTab]),
    EditorView.updateListener.of((u) => { if (u.docChanged) onChange(u.state.doc.toString()); }),
  ];
  const view = new EditorView({ parent, state: EditorState.create({ doc: text, extensions }) });

  function toRange(doc, d) {
    // a diagnostic's 1-based line:col -> [from, to) over the word there
    const line = doc.line(Math.min(Math.max(d.line || 1, 1), doc.lines));
    const from = Math.min(line.from + Math.max((d.col || 1) - 1, 0), line.to);
    const rest = doc.sliceString(from, line.to).match(/^[^\s,:{}\[\]]*/)[0];
    return [from, Math.min(line.to, from + Math.max(rest.length, 1))];
  }

  return {
    view,
    text: () => view.state.doc.toString(),
    setText(t) {
      // another file: a new state (its own undo history; no change event: the caller runs)
      view.setState(EditorState.create({ doc: t, extensions }));
    },
    showDiagnostics(diags) {
      // the markers (gutter and underline) of the server's diagnostics
      const doc = view.state.doc;
      const list = (diags || []).map((d) => {
        const [from, to] = toRange(doc, d);
        return { from, to, severity: SEVERITY[d.severity] || "error",
                 message: d.hint ? `${d.message}\nhint: ${d.hint}` : d.message };
      });
      view.dispatch(setDiagnostics(view.state, list));
    },
  };
}
