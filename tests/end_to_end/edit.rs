//! `ductus edit` over real HTTP: the server the binary starts.
