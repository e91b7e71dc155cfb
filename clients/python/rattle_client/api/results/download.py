from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    file: str,
    *,
    channels: str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["channels"] = channels

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/simulations/{id}/result/{file}".format(
            id=quote(str(id), safe=""),
            file=quote(str(file), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | str | None:
    if response.status_code == 200:
        response_200 = response.text
        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | str]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    file: str,
    *,
    client: AuthenticatedClient | Client,
    channels: str | Unset = UNSET,
) -> Response[Problem | str]:
    """The bulk data of the result, as the files themselves or as CSV.

     - `time-histories.parquet`: `time_s` and a `DOUBLE` column per channel, the units in the
      file metadata `rattle.units` (a JSON object from column to unit), the summary JSON in
      the file metadata `rattle.summary`;
    - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
    - `time-histories.csv`, `spectra.csv`: the same tables as CSV (header line, one row per
      sample or bin), streamed; `?channels=a,b` selects channels in that order.

    Args:
        id (str):
        file (str):
        channels (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | str]
    """

    kwargs = _get_kwargs(
        id=id,
        file=file,
        channels=channels,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    file: str,
    *,
    client: AuthenticatedClient | Client,
    channels: str | Unset = UNSET,
) -> Problem | str | None:
    """The bulk data of the result, as the files themselves or as CSV.

     - `time-histories.parquet`: `time_s` and a `DOUBLE` column per channel, the units in the
      file metadata `rattle.units` (a JSON object from column to unit), the summary JSON in
      the file metadata `rattle.summary`;
    - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
    - `time-histories.csv`, `spectra.csv`: the same tables as CSV (header line, one row per
      sample or bin), streamed; `?channels=a,b` selects channels in that order.

    Args:
        id (str):
        file (str):
        channels (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | str
    """

    return sync_detailed(
        id=id,
        file=file,
        client=client,
        channels=channels,
    ).parsed


async def asyncio_detailed(
    id: str,
    file: str,
    *,
    client: AuthenticatedClient | Client,
    channels: str | Unset = UNSET,
) -> Response[Problem | str]:
    """The bulk data of the result, as the files themselves or as CSV.

     - `time-histories.parquet`: `time_s` and a `DOUBLE` column per channel, the units in the
      file metadata `rattle.units` (a JSON object from column to unit), the summary JSON in
      the file metadata `rattle.summary`;
    - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
    - `time-histories.csv`, `spectra.csv`: the same tables as CSV (header line, one row per
      sample or bin), streamed; `?channels=a,b` selects channels in that order.

    Args:
        id (str):
        file (str):
        channels (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | str]
    """

    kwargs = _get_kwargs(
        id=id,
        file=file,
        channels=channels,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    file: str,
    *,
    client: AuthenticatedClient | Client,
    channels: str | Unset = UNSET,
) -> Problem | str | None:
    """The bulk data of the result, as the files themselves or as CSV.

     - `time-histories.parquet`: `time_s` and a `DOUBLE` column per channel, the units in the
      file metadata `rattle.units` (a JSON object from column to unit), the summary JSON in
      the file metadata `rattle.summary`;
    - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
    - `time-histories.csv`, `spectra.csv`: the same tables as CSV (header line, one row per
      sample or bin), streamed; `?channels=a,b` selects channels in that order.

    Args:
        id (str):
        file (str):
        channels (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | str
    """

    return (
        await asyncio_detailed(
            id=id,
            file=file,
            client=client,
            channels=channels,
        )
    ).parsed
