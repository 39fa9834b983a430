//! The named choices of scene files and `--filter`-style flags: an enum
//! whose variants each have one text name, declared once by `named_enum!`.

/// Declares an enum whose variants have scene-file names.
macro_rules! named_enum {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $text:literal,)+ }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[non_exhaustive]
        pub enum $name {
            $($(#[$vdoc])* $variant,)+
        }

        impl $name {
            /// Every variant's scene-file name, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($text,)+];
            const ALL: &'static [$name] = &[$($name::$variant,)+];

            /// The scene-file name.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self { $($name::$variant => $text,)+ }
            }

            /// The variant at `index` of [`Self::NAMES`].
            pub(crate) fn from_index(index: usize) -> Self {
                Self::ALL[index]
            }

            /// The variant named `text`, if any.
            #[must_use]
            pub fn from_name(text: &str) -> Option<Self> {
                Self::NAMES.iter().position(|n| *n == text).map(Self::from_index)
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

pub(crate) use named_enum;
